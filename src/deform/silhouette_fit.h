#pragma once
// Dense silhouettes (issue #22 item 3): after the DFFD the clone's outline matches the photos
// only at the feature points; between them (forehead, nose bridge, lips, chin, the face outline,
// the neck, the hair) it follows the generic head. The silhouette fit moves the head's occluding
// contour in each photo onto the photo's silhouette, densely, and spreads the motion smoothly
// over the surface:
//
//   min_D  sum_views sum_rim |P (D_v - T_v)|^2 + smoothness |L D|^2 + stay |D|^2
//          + anchor |D_anchors|^2
//
// over the displacement D of the skin and hair vertices from the DFFD's head (L: the surface's
// uniform graph Laplacian, so |L D|^2 is a thin-plate energy of the displacement; P: the view's
// image plane). The rim vertices of a view are those on the outline of the head's projection
// whose normal is nearly perpendicular to the view; each one's target T_v moves its projection
// along the photo silhouette's signed distance field onto the photo's outline (ICP against the
// distance field, iterated with the rims found again). First each view's projection is shifted
// by the translation that best lays the head's outline on the photo's (the frames' common offset:
// they place the head by calibrated feature points, not by its outline). The anchors (the caller's:
// the feature points measured inside the outlines, or placed by an operator) keep where the DFFD
// put them. The eyes and the teeth do not move.
//
// The photo side (masks, cameras, which rows a photo can tell) is the caller's
// (pipeline/photo_silhouettes.cc); here a view is a mask and a projection.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "core/image.h"
#include "core/mesh.h"
#include "core/status.h"

namespace cv {
template <typename T>
class Mat_;
}

namespace headclone {

/// One photo as the silhouette fit sees it.
struct SilhouetteView {
  std::string name;  ///< "front", "side": names the view in the summary
  /// One channel, the photo's size: > 0.5 where the photo shows the person.
  Image mask;
  /// Where the photo sees a point of the head's space (pixels of `mask`).
  std::function<Eigen::Vector2d(const Eigen::Vector3d&)> project;
  /// Unit vector in the head's space from the head toward the camera, along a coordinate axis
  /// (front: +z, side: +x or -x): the fit moves vertices in the plane across it.
  Eigen::Vector3d toward_camera = Eigen::Vector3d::UnitZ();
  /// Rows after this one (a garment, the shoulders, the photo's lower edge) are not compared.
  int last_row = -1;
  /// When set: false for a point of the head's space whose outline this photo cannot tell
  /// (a part that was predicted instead of measured).
  std::function<bool(const Eigen::Vector3d&)> trusted;
};

/// The distance between the head's outline in a view and the photo's: over the outline pixels
/// of the head's projection (rows up to `last_row`, the photo's border and the neck's cut left
/// out), the distance to the photo's outline.
struct ContourDistance {
  double mean_px = 0, p90_px = 0;
  int pixels = 0;  ///< outline pixels measured
};

struct SilhouetteFitOptions {
  int iterations = 3;       ///< rims found again and the fit solved again
  double smoothness = 4.0;  ///< weight of |L D|^2 against one rim vertex's data term
  /// Weight of |D|^2 per vertex: away from the rims the displacement fades back to the DFFD's
  /// head over about (smoothness / stay_weight)^(1/4) rings instead of carrying on (it also
  /// holds the rims a little short of the outline).
  double stay_weight = 0.01;
  double anchor_weight = 100.0;  ///< weight keeping each anchor in place
  double max_offset_mm = 6.0;    ///< a rim vertex further from the photo's outline is not used
  double rim_cosine = 0.4;       ///< rim vertices: |normal . toward_camera| below this
  double rim_band_px = 1.5;      ///< ... and their projection within this of the outline
  Status Check() const;
};

struct SilhouetteFitSummary {
  struct ViewSummary {
    std::string name;
    /// The shift (pixels) that lays the head's outline on the photo's before the fit: the
    /// frames' common offset from the photo (they place the head by calibrated points).
    Eigen::Vector2d offset_px = Eigen::Vector2d::Zero();
    ContourDistance before, after;  ///< with the shift
    int rim_vertices = 0;           ///< rim vertices with a target, last iteration
  };
  std::vector<ViewSummary> views;
};

/// The outline distance of `V` (the head `mesh`'s topology) in `view`; the head's outline comes
/// from its skin and hair triangles.
ContourDistance MeasureContourDistance(const Mesh& mesh, const Eigen::MatrixXd& V,
                                       const SilhouetteView& view);

class SilhouetteFit {
 public:
  /// `generic`: the generic head (parts "skin" and "hair" move).
  static Status Create(const Mesh& generic, const SilhouetteFitOptions& options,
                       SilhouetteFit* fit);
  /// Moves the skin and hair vertices of `V` (the generic topology, the DFFD's head) so that its
  /// outlines follow the views' photos; the vertices `anchors` keep their place. `summary`
  /// (optional) gets the outline distances.
  void Apply(const std::vector<SilhouetteView>& views, const std::vector<int>& anchors,
             Eigen::MatrixXd* V, SilhouetteFitSummary* summary = nullptr) const;
  /// The outline distances of `V` in the views (after the shift), without fitting: `before` and
  /// `after` are the same, `rim_vertices` 0.
  SilhouetteFitSummary Measure(const std::vector<SilhouetteView>& views,
                               const Eigen::MatrixXd& V) const;

 private:
  /// Per view: the photo's signed distance, the view shifted onto it, the distances before.
  void Prepare(const std::vector<SilhouetteView>& given, const Eigen::MatrixXd& V,
               std::vector<SilhouetteView>* views, std::vector<cv::Mat_<float>>* photo,
               SilhouetteFitSummary* summary) const;
  const Mesh* generic_ = nullptr;
  SilhouetteFitOptions options_;
  std::vector<char> outer_;  ///< per face: skin or hair (the outline's and the movable ones)
  std::vector<std::pair<int, int>> neck_cut_;  ///< the neck's boundary loop, its edges
  std::vector<int> movable_;                   ///< skin and hair vertices, in order
  std::vector<int> slot_;  ///< per vertex: its index in movable_, -1 when it stays
  std::vector<char>
      rim_allowed_;  ///< per vertex: may be a rim vertex (not on the surface's openings)
  Eigen::SparseMatrix<double> smooth_;  ///< smoothness * L^T L, over movable_
};

}  // namespace headclone
