#pragma once
// The head's proportions checked against the range of real heads, and the parts of the head a
// photo could not show (cut off by the frame) or showed implausibly (a wall taken for skull, a
// face-only photo's forehead cut taken for the top of the head): their observations are dropped,
// so that the 3D stage predicts them from the generic head (ALGORITHMS.md's typical-face
// relation), and the warnings say so.

#include <string>
#include <vector>

#include "core/generic_head.h"
#include "normalize/photo_normalize.h"
#include "points/feature_points_3d.h"

namespace headclone {

struct HeadProportionOptions {
  /// A fitted head's depth (nose tip to the back of the head) over its width, and its height
  /// (top to chin) over its width, may differ from the generic head's by this factor either way
  /// (adult heads: cephalic index 0.70-0.95, so length over breadth varies by about +-17 % about
  /// its middle).
  double max_ratio_factor = 1.25;
  Status Check() const;
};

struct HeadProportions {
  double width_mm = 0, depth_mm = 0, height_mm = 0;  ///< of the 3D points, in the view frames
  /// Parts whose observations were dropped: "top of the head", "back of the head".
  std::vector<std::string> predicted;
  std::vector<std::string> warnings;
};

/// Measures `points` (BuildFeaturePoints3d's, in the view frames) and drops from `observations`
/// the parts that were cut off by a photo's frame or whose proportions fall outside the range.
/// The caller builds the points again when `predicted` is not empty.
HeadProportions CheckHeadProportions(const GenericHead& head, const NormalizedPhotos& photos,
                                     const Eigen::MatrixXd& points,
                                     const HeadProportionOptions& options,
                                     std::vector<FeatureObservation>* observations);

}  // namespace headclone
