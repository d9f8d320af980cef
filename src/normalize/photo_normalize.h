#pragma once
// Normalization of the two photos (paper section 2.1): find the face (dlib HOG + the 68-point
// shape model) on the front photo, the head silhouettes on both (against the studio backdrop),
// make the side photo face left (mirror when the profile faces right), measure the head height in
// both views and bring both into the frames of the front and side wireframes: millimetres of the
// generic head, front (x, y) and side (z, y), with y agreeing between the views.
// dlib stays inside photo_normalize.cc.

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/generic_head.h"
#include "core/image.h"

namespace headclone {

/// The face detector file the build writes (tools/make_face_detector): dlib's frontal face
/// detector in dlib's plain serialization; the installed copy (share/headclone/models beside the
/// executable's bin/) when there is one, else the build tree's (core/data_folder.h).
std::string DefaultFaceDetectorFile();

struct NormalizeOptions {
  std::string landmark_model = "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";
  /// dlib's frontal face detector, serialized: it loads in milliseconds, where decoding the
  /// compressed copy inside dlib takes 0.4-0.5 s of CPU in every process. Empty: that copy is
  /// decoded (the same detector).
  std::string face_detector = DefaultFaceDetectorFile();
  /// OpenCV's profile-face cascade (Debian package opencv-data), run on the side photo both ways
  /// round: it tells which way the profile faces when the silhouette cannot, and bounds the rows
  /// where the nose tip is looked for.
  std::string profile_cascade = "/usr/share/opencv4/lbpcascades/lbpcascade_profileface.xml";
  /// false: the cascade is neither loaded nor run (side views rendered facing left, as range
  /// scans' are); the silhouette alone decides.
  bool profile_detector = true;
  /// Colour distance (RGB, 0..1) from the backdrop above which a pixel belongs to the subject.
  double background_threshold = 0.12;
  /// Front photos whose head roll (from the level landmark pairs) exceeds this are turned upright
  /// before the landmarks are found again; smaller rolls are the face's own asymmetry.
  double roll_correction_degrees = 2.0;
  /// Side photos whose head pitch relative to the front photo (fitted from the heights of the
  /// profile marks against the front landmarks) exceeds this are turned to agree before the side
  /// frame is measured again. The estimate scatters by about 1.5 degrees on upright subjects
  /// (face shapes differ between the front landmarks and the profile's extrema).
  double pitch_correction_degrees = 3.0;
  /// Photos whose longer side exceeds this many pixels (a 12-24 megapixel phone photo) are
  /// scaled down to it (area average) before anything else: detection, the frames and the
  /// texture all work on the smaller copy, and features.json's pixels refer to it. A head in a
  /// 2048-pixel photo framed to the shoulders is still about 600 pixels tall.
  int max_photo_side = 2048;
  /// A side photo whose profile cannot be read (no face side, no marks, no person found against
  /// its background) is left out, with a warning naming why and what to do, and the depth comes
  /// from the typical-face relation (report.json's `parts` says predicted). True: such a pair is
  /// refused instead (an input error naming the side photo), for runs that would rather retake it.
  bool require_side = false;
  Status Check() const;
};

/// The cameras of the photos: each one's 35 mm-equivalent focal length (mm; the full frame's
/// 43.27 mm diagonal is the photo's diagonal), from the photo's EXIF or the user. 0: an
/// orthographic camera (renders; a photo from far away). A pinhole camera near the head sees
/// the nose larger than the ears and the top of the head lower than it is: the frames undo that
/// to first order (each point at the generic head's depth; ViewFrame::Orthographic).
struct PhotoCameras {
  double front_focal_35mm = 0, side_focal_35mm = 0;
  Status Check() const;
};

/// One view (its normalized image: the side one mirrored when needed) mapped into its wireframe
/// frame: h = h_sign * mm * (u - origin.u), y = y0 - mm * (v - origin.v).
struct ViewFrame {
  double mm_per_pixel = 1;
  double h_sign = 1;  ///< +1 front (image right = +x), -1 side (image right = -z)
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< pixel that maps to (0, y0)
  double y0 = 0;
  bool mirrored = false;  ///< the side photo was flipped so that the nose points left
  int width = 0, height = 0;
  /// The pinhole camera's focal length in pixels of the normalized photo (0: orthographic) and
  /// its principal point there (the photo's centre, moved with the photo's turns and mirroring).
  double focal_px = 0;
  Eigen::Vector2d principal = Eigen::Vector2d::Zero();
  /// Front: (x, y); side: (z, y).
  Eigen::Vector2d ToModel(const Eigen::Vector2d& px) const;
  Eigen::Vector2d ToPixel(const Eigen::Vector2d& model) const;
  /// Where an orthographic camera with the frame's scale would see the point seen at `px` whose
  /// depth toward the camera is `depth_mm` (front: the generic head's z; side: its x on the side
  /// the photo shows), to first order: mm_per_pixel holds at depth 0, which the camera sees from
  /// focal_px * mm_per_pixel. `px` itself when the camera is orthographic.
  Eigen::Vector2d Orthographic(const Eigen::Vector2d& px, double depth_mm) const;
  /// Orthographic in the frame's model coordinates: the point the pinhole camera measured at
  /// `model` as the orthographic one would have (`model` itself when orthographic).
  Eigen::Vector2d OrthographicModel(const Eigen::Vector2d& model, double depth_mm) const;
  /// The inverse of OrthographicModel: where the pinhole camera sees the point an orthographic
  /// camera would see at `model` (frame coordinates; `model` itself when orthographic).
  Eigen::Vector2d PerspectiveModel(const Eigen::Vector2d& model, double depth_mm) const;
};

struct FrontMeasurements {
  std::array<Eigen::Vector2d, 68> landmarks;           ///< iBUG 68 points, pixels
  Eigen::Vector4i face_box = Eigen::Vector4i::Zero();  ///< left, top, width, height
  std::vector<int> left_edge, right_edge;  ///< per image row: silhouette extent (-1: none)
  int top_row = 0;                         ///< top of the head (first silhouette row)
  double roll_degrees = 0;      ///< head tilt measured from the level landmark pairs (Ceres)
  bool roll_corrected = false;  ///< the photo was turned upright (front is the turned photo)
  /// No plain backdrop: the person was separated from the background (GrabCut, seeded from the
  /// face); NormalizedPhotos::front_coverage holds the mask.
  bool person_segmented = false;
  /// The photo as given was scaled by this to fit NormalizeOptions::max_photo_side (1: not).
  double photo_scale = 1;
  /// The rows of the landmarks that pair with the profile marks ("top", "nasion", "nose_tip",
  /// "subnasale", "upper_lip", "stomion", "lower_lip", "chin"), with the camera's perspective
  /// undone (ViewFrame::Orthographic at each mark's generic depth).
  std::vector<std::pair<std::string, double>> mark_rows;
};

struct SideMeasurements {
  std::vector<int> front_edge, back_edge;  ///< per row of the (mirrored) side photo, -1: none
  int top_row = 0;
  Eigen::Vector2d nose_tip = Eigen::Vector2d::Zero(), chin = Eigen::Vector2d::Zero();  ///< pixels
  bool was_facing_right = false;
  /// The profile cascade's best face (left, top, width, height; pixels of the normalized side
  /// photo), all zero when it found none.
  Eigen::Vector4i face_box = Eigen::Vector4i::Zero();
  /// Marks of the profile from the extrema of its silhouette (pixels of the normalized side
  /// photo): "nasion", "nose_tip", "subnasale", "upper_lip", "stomion", "lower_lip", "chin"
  /// (the chin's lower edge), and "top". Marks the profile does not show clearly are absent.
  std::map<std::string, Eigen::Vector2d> marks;
  /// Per mark paired with a front landmark: front height minus the side frame's height there
  /// (mm), after the fit and before the calibration's bias is taken off.
  std::map<std::string, double> height_residual_mm;
  /// Head pitch in the side photo relative to the front one (degrees; positive: the side photo
  /// showed the head tipped forward, chin down), fitted with Ceres from the marks' heights.
  double pitch_degrees = 0;
  bool pitch_corrected = false;  ///< the side photo was turned by pitch_degrees (side is turned)
  /// No plain backdrop: the person was separated from the background (GrabCut, seeded from the
  /// profile cascade's face); NormalizedPhotos::side_coverage holds the mask.
  bool person_segmented = false;
  double photo_scale = 1;  ///< as FrontMeasurements::photo_scale
};

/// Systematic height differences (mm) between front landmarks and the profile marks paired with
/// them, measured on photos of the generic head itself (PhotoPipeline::Create): dlib's nose tip
/// is not exactly the profile's most protruding row, and so on.
struct NormalizeCalibration {
  std::map<std::string, double> side_height_bias_mm;
};

struct NormalizedPhotos {
  Image front, side;  ///< side mirrored when needed (nose toward image left)
  bool has_side = false;
  FrontMeasurements front_m;
  SideMeasurements side_m;
  ViewFrame front_frame, side_frame;
  /// Optional (one channel, same size as the photo): 1 where the photo shows the subject. Renders
  /// of an open scan set it (holes show backdrop inside the silhouette); empty: the silhouette
  /// rows alone decide.
  Image front_coverage, side_coverage;
  std::vector<std::string> warnings;
};

/// The inputs of the photo path, for naming the file an error is about: the two photos and the
/// feature points given instead of detected (PhotoPipeline::RunWithFeatures).
enum class PhotoInput { kFront, kSide, kFeatures };

/// Loads the landmark model once; reuse for many photo pairs.
class PhotoNormalizer {
 public:
  static Status Create(const NormalizeOptions& options,
                       std::unique_ptr<PhotoNormalizer>* normalizer);
  ~PhotoNormalizer();
  /// Another normalizer for another thread: its own copy of the face detector (dlib's detector is
  /// not to be shared between threads), the landmark model shared (it is only read).
  Status Clone(std::unique_ptr<PhotoNormalizer>* normalizer) const;
  /// `side` may be empty (front only). Errors: no face, several faces, a side photo without a
  /// profile silhouette; `failed`, when given, is then set to the photo the error is about
  /// (kFront or kSide).
  /// `face_box` (left, top, width, height), when the caller knows where the one face is (a
  /// rendered scan), replaces the face detector.
  Status Normalize(const GenericHead& head, const Image& front, const Image& side,
                   NormalizedPhotos* out, const Eigen::Vector4i* face_box = nullptr,
                   PhotoInput* failed = nullptr) const;
  /// Frontal faces in `image` (dlib HOG, no upsampling): boxes (left, top, width, height) with
  /// the detector's confidence, best first. For choosing among candidate views of a scan.
  struct Face {
    Eigen::Vector4i box = Eigen::Vector4i::Zero();
    double confidence = 0;
  };
  std::vector<Face> FindFaces(const Image& image) const;
  /// Bias of the front/side height pairs, subtracted before the side frame is fitted.
  void SetCalibration(const NormalizeCalibration& calibration) { calibration_ = calibration; }
  /// The cameras of the photos Normalize is given from now on (orthographic until set).
  void SetCameras(const PhotoCameras& cameras) { cameras_ = cameras; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  NormalizeOptions options_;
  NormalizeCalibration calibration_;
  PhotoCameras cameras_;
  PhotoNormalizer() = default;
};

}  // namespace headclone
