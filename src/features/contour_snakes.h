#pragma once
// The contour snakes of the automatic detection (internal to the features module; the one-contour
// entry point, RefineContourWithSnake, is in photo_features.h).

#include "features/photo_features.h"

namespace headclone {

/// RefineContourWithSnake on every contour the landmarks and silhouettes leave to the wireframe
/// (hairline, brows, nose; on the side, when there is a side photo, ear and side hairline).
Status RefineContoursWithSnakes(const GenericHead& head, const NormalizedPhotos& photos,
                                const FeatureDetectionOptions& options, DetectedFeatures* r);

}  // namespace headclone
