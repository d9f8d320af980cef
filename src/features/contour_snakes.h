#pragma once
// The contour snakes of the automatic detection (internal to the features module; the one-contour
// entry point, RefineContourWithSnake, is in photo_features.h).

#include "features/photo_features.h"

namespace headclone {

/// RefineContourWithSnake on every contour the landmarks and silhouettes leave to the wireframe
/// (hairline, brows, nose; on the side, when there is a side photo, ear and side hairline).
/// Errors: a snake that fails (ProcessingError naming the contour); a contour the snake does not
/// apply to (no side photo, no start, too small) is left as it is.
Status RefineContoursWithSnakes(const GenericHead& head, const NormalizedPhotos& photos,
                                const FeatureDetectionOptions& options, DetectedFeatures* r);

}  // namespace headclone
