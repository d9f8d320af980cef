#include "pipeline/photo_silhouettes.h"

#include <algorithm>

namespace headclone {
namespace {

// The mask of a photo's silhouette rows ([from, to] columns per row, -1: none).
Image RowMask(int width, int height, const std::vector<int>& from, const std::vector<int>& to) {
  Image mask(width, height, 1, 0.f);
  for (int y = 0; y < height && y < static_cast<int>(from.size()); ++y)
    if (from[y] >= 0 && to[y] >= from[y])
      for (int x = std::max(from[y], 0); x <= std::min(to[y], width - 1); ++x) mask.at(x, y, 0) = 1;
  return mask;
}

// The last row the fit compares: above where the neck meets the shoulders (the first row below
// the chin whose silhouette is wider than `factor` times its width at `reference_row`), a
// garment's cut or the photo's lower edge, less 2 % of the silhouette's height.
int LastRow(const std::vector<int>& from, const std::vector<int>& to, double chin_row,
            double reference_row, double factor) {
  const int n = static_cast<int>(std::min(from.size(), to.size()));
  auto width = [&](int y) { return y >= 0 && y < n && from[y] >= 0 ? to[y] - from[y] + 1 : -1; };
  int top = 0;
  while (top < n && width(top) < 0) ++top;
  const int ref = static_cast<int>(reference_row), chin = static_cast<int>(chin_row);
  if (top >= n || width(ref) <= 0) return -1;
  int last = std::max(chin, top);
  while (last + 1 < n && width(last + 1) > 0 && width(last + 1) <= factor * width(ref)) ++last;
  return last - static_cast<int>(0.02 * (last - top));
}

bool Predicted(const HeadProportions& p, const char* part) {
  return std::find(p.predicted.begin(), p.predicted.end(), part) != p.predicted.end();
}

}  // namespace

std::vector<SilhouetteView> PhotoSilhouetteViews(const GenericHead& head,
                                                 const NormalizedPhotos& photos,
                                                 const ViewFrame& front, const ViewFrame& side,
                                                 const Similarity& to_generic,
                                                 const Eigen::MatrixXd& fitted_points,
                                                 const HeadProportions& proportions) {
  // A predicted top: the photo's outline above the middle of the forehead (halfway from the
  // nasion to the top of the head) is not the head's.
  double top_limit = 1e300;
  if (Predicted(proportions, "top of the head")) {
    const int nasion = head.FindPoint("nasion"), top = head.FindPoint("head_top");
    if (nasion >= 0 && top >= 0)
      top_limit = 0.5 * (fitted_points(nasion, 1) + fitted_points(top, 1));
  }
  const bool back_predicted = Predicted(proportions, "back of the head");
  auto photo_point = [to_generic](const Eigen::Vector3d& X) {
    return ((X - to_generic.translation) / to_generic.scale).eval();
  };
  std::vector<SilhouetteView> views;
  {
    const ViewFrame ff = front;
    SilhouetteView v;
    v.name = "front";
    const FrontMeasurements& m = photos.front_m;
    v.mask = RowMask(photos.front.width, photos.front.height, m.left_edge, m.right_edge);
    // The neck is narrower than the cheeks at the mouth; the shoulders are wider.
    v.last_row = LastRow(m.left_edge, m.right_edge, m.landmarks[8].y(),
                         0.5 * (m.landmarks[48].y() + m.landmarks[54].y()), 1.0);
    v.project = [ff, photo_point](const Eigen::Vector3d& X) {
      const Eigen::Vector3d p = photo_point(X);
      return ff.ToPixel(ff.PerspectiveModel({p.x(), p.y()}, X.z()));
    };
    v.toward_camera = Eigen::Vector3d::UnitZ();
    if (top_limit < 1e300)
      v.trusted = [top_limit](const Eigen::Vector3d& X) { return X.y() < top_limit; };
    views.push_back(std::move(v));
  }
  if (photos.has_side) {
    const ViewFrame sf = side;
    SilhouetteView v;
    v.name = "side";
    const SideMeasurements& m = photos.side_m;
    v.mask = RowMask(photos.side.width, photos.side.height, m.front_edge, m.back_edge);
    // The neck is much shallower than the head at the nose; the chest and back are not.
    v.last_row = LastRow(m.front_edge, m.back_edge, m.chin.y(), m.nose_tip.y(), 0.8);
    v.project = [sf, photo_point](const Eigen::Vector3d& X) {
      const Eigen::Vector3d p = photo_point(X);
      return sf.ToPixel(sf.PerspectiveModel({p.z(), p.y()}, sf.mirrored ? -X.x() : X.x()));
    };
    v.toward_camera = Eigen::Vector3d(sf.mirrored ? -1 : 1, 0, 0);
    if (top_limit < 1e300 || back_predicted)
      v.trusted = [top_limit, back_predicted](const Eigen::Vector3d& X) {
        // The generic head's origin lies between the ears: z < 0 is behind them.
        return X.y() < top_limit && !(back_predicted && X.z() < 0);
      };
    views.push_back(std::move(v));
  }
  return views;
}

}  // namespace headclone
