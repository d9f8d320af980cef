#include "pipeline/head_proportions.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace headclone {

Status HeadProportionOptions::Check() const {
  if (!(max_ratio_factor >= 1.05 && max_ratio_factor <= 3))
    return Status::InvalidArgument("max_ratio_factor must be in 1.05..3");
  return Status::Ok();
}

namespace {

struct Extent {
  double width = 0, depth = 0, height = 0;
};

// Width: the widest pair of outline points; depth: nose tip to the farthest back-of-head point;
// height: top to chin.
Extent Measure(const GenericHead& head, const Eigen::MatrixXd& P) {
  Extent e;
  double min_x = 1e300, max_x = -1e300, min_z = 1e300;
  for (size_t i = 0; i < head.points.size(); ++i) {
    const std::string& g = head.points[i].group;
    if (g == "outline" || g == "hair_silhouette") {
      min_x = std::min(min_x, P(i, 0));
      max_x = std::max(max_x, P(i, 0));
    }
    if (g == "back") min_z = std::min(min_z, P(i, 2));
  }
  const int nose = head.FindPoint("nose_tip"), top = head.FindPoint("head_top"),
            chin = head.FindPoint("chin_bottom");
  e.width = max_x - min_x;
  e.depth = P(nose, 2) - min_z;
  e.height = P(top, 1) - P(chin, 1);
  return e;
}

// True when a silhouette's top row, or the side silhouette's back edge, touches the photo's
// border: the frame cut the head there.
bool TopCut(const NormalizedPhotos& photos) {
  return photos.front_m.top_row <= 0 || (photos.has_side && photos.side_m.top_row <= 0);
}

bool BackCut(const NormalizedPhotos& photos) {
  if (!photos.has_side) return false;
  int touching = 0, rows = 0;
  for (int e : photos.side_m.back_edge) {
    if (e < 0) continue;
    ++rows;
    touching += e >= photos.side_frame.width - 2;
  }
  return rows > 0 && touching > 0.05 * rows;
}

// The observations of the points `part` picks, in the views given, dropped.
template <typename Part>
void Drop(const GenericHead& head, Part part, bool front, bool side,
          std::vector<FeatureObservation>* obs) {
  for (size_t i = 0; i < head.points.size(); ++i) {
    if (!part(head.points[i])) continue;
    if (front) (*obs)[i].in_front = false;
    if (side) (*obs)[i].in_side = false;
  }
}

}  // namespace

HeadProportions CheckHeadProportions(const GenericHead& head, const NormalizedPhotos& photos,
                                     const Eigen::MatrixXd& points,
                                     const HeadProportionOptions& options,
                                     std::vector<FeatureObservation>* observations) {
  HeadProportions r;
  Eigen::MatrixXd G(head.points.size(), 3);
  for (size_t i = 0; i < head.points.size(); ++i)
    G.row(i) = head.PointPosition(static_cast<int>(i)).transpose();
  const Extent fit = Measure(head, points), gen = Measure(head, G);
  r.width_mm = fit.width, r.depth_mm = fit.depth, r.height_mm = fit.height;
  if (!(fit.width > 0 && gen.width > 0)) return r;
  const double f = options.max_ratio_factor;
  auto outside = [&](double ratio, double generic) {
    return !(ratio <= generic * f && ratio >= generic / f);
  };
  const double depth_ratio = fit.depth / fit.width, gen_depth = gen.depth / gen.width;
  const double height_ratio = fit.height / fit.width, gen_height = gen.height / gen.width;
  const bool back_cut = BackCut(photos), top_cut = TopCut(photos);
  if (back_cut || (photos.has_side && outside(depth_ratio, gen_depth))) {
    r.predicted.push_back("back of the head");
    r.warnings.push_back(fmt::format(
        "the back of the head {} (a head {:.0f} mm deep for {:.0f} mm wide; the generic head's "
        "ratio is {:.2f}): it is predicted from the generic head, not measured",
        back_cut ? "is cut off by the side photo's frame"
                 : "seen in the side photo is outside the range of real heads",
        fit.depth, fit.width, gen_depth));
    Drop(
        head, [](const FeaturePoint& p) { return p.group == "back"; }, false, true, observations);
  }
  if (top_cut || outside(height_ratio, gen_height)) {
    r.predicted.push_back("top of the head");
    r.warnings.push_back(fmt::format(
        "the top of the head {} (a head {:.0f} mm from top to chin for {:.0f} mm wide; the "
        "generic head's ratio is {:.2f}): it is predicted from the generic head, not measured",
        top_cut ? "is cut off by the photo's frame" : "is outside the range of real heads",
        fit.height, fit.width, gen_height));
    Drop(
        head,
        [](const FeaturePoint& p) { return p.name == "head_top" || p.name.rfind("crown", 0) == 0; },
        true, true, observations);
  }
  return r;
}

}  // namespace headclone
