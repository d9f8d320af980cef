#pragma once
// 3D feature points from the 2D points of a front and a side view (paper section 2.3;
// ALGORITHMS.md section 7.1), and the global similarity into the generic head's space.
//
// Rules: a point seen in both views takes x and y from the front and z from the side (y from the
// side for the ears); left/right pairs copy the side's z (and the ears' y) to the unseen partner;
// front-only points get z, and side-only points off the midline get x, from a typical-face
// relation fitted on the points seen in both views (here: an affine map of the generic head's
// coordinate onto the measured one). Without a side view every z comes from that relation.

#include <string>
#include <vector>

#include "core/generic_head.h"

namespace headclone {

/// What the two views measured for one feature point, in the normalized view frames: the front
/// frame gives (x, y), the side frame (z, y) (the frames share y after normalization).
struct FeatureObservation {
  bool in_front = false, in_side = false;
  Eigen::Vector2d front = Eigen::Vector2d::Zero();  ///< (x, y)
  Eigen::Vector2d side = Eigen::Vector2d::Zero();   ///< (z, y)
};

struct FeaturePoints3dOptions {
  /// Fit the relation for front-only z as z = a * z_generic + b (false: z = a * z_generic + b with
  /// a fixed to the front view's scale, for a poor side view).
  bool fit_depth_scale = true;
  /// Front-only points of the face take part of the profile's own relief at their height (the
  /// measured profile depth minus the relation's), fading as a Gaussian of their distance from
  /// the midline with this sigma (generic mm); 0: the relation alone.
  double profile_relief_mm = 30;
  Status Check() const {
    if (!(profile_relief_mm >= 0 && profile_relief_mm <= 200))
      return Status::InvalidArgument("profile_relief_mm must be in 0..200");
    return Status::Ok();
  }
};

struct FeaturePoints3dResult {
  Eigen::MatrixXd points;                   ///< #points by 3, in the view frames
  std::vector<std::string> source;          ///< per point: how its coordinates were obtained
  double width_scale = 1, depth_scale = 1;  ///< relation slopes (measured per generic mm)
  double midline_x = 0;                     ///< x of the face's midline in the front frame
  bool side_used = false;
  std::vector<std::string> warnings;
};

/// `observations` is indexed like head.points. Needs at least 3 front points on both sides of the
/// face; the side view is optional (a warning says z came from the relation alone).
Status BuildFeaturePoints3d(const GenericHead& head,
                            const std::vector<FeatureObservation>& observations,
                            const FeaturePoints3dOptions& options, FeaturePoints3dResult* result);

/// Scale s and translation t minimising |s * points + t - target|^2 (no rotation: the views are
/// already aligned with the axes), as in the paper's "global translation and scaling".
struct Similarity {
  double scale = 1;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::MatrixXd Apply(const Eigen::MatrixXd& P) const {
    return (scale * P).rowwise() + translation.transpose();
  }
  /// The inverse map: points of the target space back into the source space.
  Eigen::MatrixXd Invert(const Eigen::MatrixXd& P) const {
    return (P.rowwise() - translation.transpose()) / scale;
  }
};
Similarity FitScaleTranslation(const Eigen::MatrixXd& points, const Eigen::MatrixXd& target);

}  // namespace headclone
