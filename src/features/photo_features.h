#pragma once
// Feature points on the two normalized photos (paper 2.2), automatic initialization: dlib's 68
// landmarks give the eyes, brows, nose, mouth and jaw on the front; the head silhouettes give
// the hair outline, neck and top of the head on the front and the profile and back of the head
// on the side (at the heights the front measured: y agrees between the views); the remaining
// points come from the generic wireframes fitted to those by a similarity. Each point records
// where it came from, its confidence and whether it is anchored (a sure point the snakes keep).

#include <string>
#include <string_view>
#include <vector>

#include "features/eye_aperture.h"
#include "features/structured_snake.h"
#include "normalize/photo_normalize.h"
#include "points/feature_points_3d.h"
#include "render/camera.h"

namespace headclone {

/// Where a detected point's position in one view came from.
enum class PointSource {
  kNone,             ///< nothing yet (a view the point has no position in)
  kLandmark,         ///< dlib's landmarks
  kLandmarkContour,  ///< the fitted front wireframe's prediction moved onto dlib's jaw contour
  kSilhouette,       ///< the front silhouette
  kProfile,          ///< the side silhouette (profile and back of the head)
  kSnake,            ///< a structured snake that ended on a clear edge
  kWireframe,        ///< a fitted wireframe's prediction (not a measurement)
  kOperator,         ///< placed or vouched for by an operator (the editor, an edited features.json)
  kSketch,           ///< drawn by an operator's stroke
};

/// The name features.json gives a source: "landmark", "landmark_contour", "silhouette",
/// "profile", "snake", "wireframe", "operator", "sketch"; "" for kNone.
const char* PointSourceName(PointSource source);
/// The source PointSourceName names; false for any other string ("" among them).
bool ParsePointSource(std::string_view name, PointSource* source);
/// kOperator or kSketch: a point an operator placed, used as given (no calibration).
bool OperatorSource(PointSource source);

/// A point in one photo.
struct ViewPoint {
  /// Detected or placed in this view (features.json has the view). The side wireframe's
  /// predictions for the snakes' start (ear, side hairline) have a position and the source
  /// kWireframe without being seen.
  bool seen = false;
  Eigen::Vector2d px = Eigen::Vector2d::Zero();  ///< pixels of the normalized photo
  double confidence = 0;
  bool anchored = false;  ///< a sure point the snakes keep
  PointSource source = PointSource::kNone;
  bool operator==(const ViewPoint&) const = default;
};

struct DetectedPoint {
  ViewPoint front, side;
  /// `v`: View::kFront or View::kSide.
  ViewPoint& view(View v) { return v == View::kSide ? side : front; }
  const ViewPoint& view(View v) const { return v == View::kSide ? side : front; }
  bool operator==(const DetectedPoint&) const = default;
};

/// Systematic offsets between what the detectors find and the generic head's own definitions of
/// the points (dlib's brow points sit on the brow hair, the silhouette rows shift ...), measured
/// by running the detection on photos of the generic head itself (mm, in the view frames).
struct DetectionCalibration {
  std::vector<Eigen::Vector2d> front, side;  ///< per point; zero where not measured
  bool empty() const { return front.empty(); }
};

struct DetectedFeatures {
  std::vector<DetectedPoint> points;  ///< indexed like GenericHead::points
  /// The subject's right and left eye in the front photo (eye_aperture.h); a closed eye's lid
  /// points were moved onto its lash line.
  std::array<EyeAperture, 2> eyes{};
  /// The measurements handed to the 3D stage, corrected by `calibration` when given
  /// (wireframe-predicted points are left out: the 3D stage's own relations place them).
  std::vector<FeatureObservation> Observations(
      const NormalizedPhotos& photos, const DetectionCalibration* calibration = nullptr) const;
};

/// The subject's right and left eye in the front photo, from dlib's six points of each.
std::array<EyeAperture, 2> MeasureEyes(const NormalizedPhotos& photos);

/// The observations as orthographic cameras with the view frames' scales would have made them,
/// for photos taken with a pinhole camera (ViewFrame::focal_px > 0; unchanged otherwise): to
/// first order, each point at the generic head's depth toward that camera (front: z; side: x on
/// the side the photo shows, -x when it was mirrored).
void UndoPerspective(const GenericHead& head, const NormalizedPhotos& photos,
                     std::vector<FeatureObservation>* observations);

/// Runs on the detections of the generic head's own photos: residual = measured - generic.
DetectionCalibration CalibrateDetection(const GenericHead& head, const NormalizedPhotos& photos,
                                        const DetectedFeatures& detected);

/// The contour snakes' settings: SnakeOptions' defaults, keeping the shape they start with (a
/// wireframe's) and the edge potential normalised by its 98th percentile (so that a silhouette
/// does not flatten a contour's weaker edges).
SnakeOptions ContourSnakeOptions();

struct FeatureDetectionOptions {
  /// Structured snakes on the contours the landmarks and silhouettes leave to the wireframe
  /// (hairlines, brows, nose, ear); false: those points stay wireframe predictions.
  bool snakes = true;
  double snake_max_offset_mm = 5.0;  ///< a node that would move further is not trusted
  double snake_min_edge = 0.3;  ///< edge potential (0..1) a node must end on to be a measurement
  /// The snakes' own settings. Their max_offset (pixels) is set on each photo from
  /// snake_max_offset_mm and must be left 0 here.
  SnakeOptions snake = ContourSnakeOptions();
  Status Check() const;
};

/// Errors: invalid options; a contour snake that fails (a generic head whose contours the snake
/// cannot run on), naming the contour.
Status DetectPhotoFeatures(const GenericHead& head, const NormalizedPhotos& photos,
                           DetectedFeatures* out,
                           const FeatureDetectionOptions& options = FeatureDetectionOptions());

/// The structured snake of one wireframe contour of `view` (View::kFront or View::kSide) from the
/// points' current positions in `features`, coarse to fine on the region's colour blend (the hair's
/// for the hairlines, luminance otherwise): anchored nodes are kept; a free node that ends on a
/// clear edge, within FeatureDetectionOptions::snake_max_offset_mm of its start, becomes a kSnake
/// measurement, the others stay. The snake runs with FeatureDetectionOptions::snake (by default
/// it keeps the shape it starts with). False when the contour is unknown, has no start or its
/// crop is under 16 pixels, and when the snake fails: then `failure`, when given, holds the
/// snake's error (it is Ok otherwise).
bool RefineContourWithSnake(const GenericHead& head, const NormalizedPhotos& photos, View view,
                            const std::string& contour, const FeatureDetectionOptions& options,
                            DetectedFeatures* features, Status* failure = nullptr);

/// features.json keeps pixel positions to 1/100 pixel: `p` as written there.
Eigen::Vector2d RoundFeaturePixel(const Eigen::Vector2d& p);
/// Every point's pixels as features.json keeps them: what a rerun from the file sees.
void RoundFeaturePixels(DetectedFeatures* features);

/// Reads the "points" of a features.json written by `headclone photos` (possibly edited: a point
/// an operator placed carries "source": "operator" and is used as given, without calibration; a
/// view without "source" is taken as the operator's). Every generic feature point must appear
/// once, every source must be one PointSourceName gives; errors name the file and the point.
Status ReadFeaturesJson(const std::string& path, const GenericHead& head, DetectedFeatures* out);

}  // namespace headclone
