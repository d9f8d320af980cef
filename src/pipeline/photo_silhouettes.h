#pragma once
// The photos as the silhouette fit (deform/silhouette_fit.h) sees them: each photo's person
// silhouette as a mask, the camera that maps the head's (generic) space into it, the rows the
// photo can tell (not the garment, the shoulders or the frame), and the parts it cannot (a top or
// back of the head that was predicted instead of measured, head_proportions.h).

#include <vector>

#include "deform/silhouette_fit.h"
#include "normalize/photo_normalize.h"
#include "pipeline/head_proportions.h"
#include "points/feature_points_3d.h"

namespace headclone {

/// The front view, and the side view when there is a side photo. `front` and `side` map the
/// frames' millimetres to the photos' pixels (PixelFrame of the photos' frames); `to_generic`
/// maps the frames into the head's space; `fitted_points` (#points by 3, the head's space) place
/// the limit of a predicted top of the head.
std::vector<SilhouetteView> PhotoSilhouetteViews(const GenericHead& head,
                                                 const NormalizedPhotos& photos,
                                                 const ViewFrame& front, const ViewFrame& side,
                                                 const Similarity& to_generic,
                                                 const Eigen::MatrixXd& fitted_points,
                                                 const HeadProportions& proportions);

}  // namespace headclone
