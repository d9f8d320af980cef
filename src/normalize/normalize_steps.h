#pragma once
// The steps of PhotoNormalizer::Normalize (photo_normalize.h) and the data they hand on.
// Internal to the normalize module: only its .cc files include this header; no dlib, Ceres or
// OpenCV type appears here.
//
//   photo_normalize.cc   the normalizer: dlib's face detector and landmark model, OpenCV's profile
//                        cascade, and Normalize's sequence
//   silhouette.cc        the subject against the backdrop: per-row extents of the silhouettes
//   person_mask.cc       the person against any background (GrabCut seeded from the face), the
//                        garment cut off below the chin
//   photo_rotation.cc    a photo turned about a point (roll and pitch corrections)
//   pose_fits.cc         the head's roll (front landmarks) and the side frame's heights and pitch
//                        (profile marks against front landmarks), both with Ceres
//   profile_marks.cc     nasion, nose tip, lips and chin on the profile silhouette
//   view_frames.cc       the front frame; the side photo's direction, pitch and frame

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/generic_head.h"
#include "core/image.h"
#include "normalize/photo_normalize.h"

namespace headclone::normalize {

// ---- silhouette.cc

/// Per channel, the median of the photo's top row and side columns (the bottom row is where the
/// person leaves the frame).
Eigen::Vector3f BorderMedian(const Image& img);

/// The backdrop colour is the median of the border pixels (BorderMedian); the subject is what
/// differs from it by more than `threshold` (RGB distance). Row-major, width * height.
std::vector<char> ForegroundMask(const Image& img, double threshold);

/// Per row, the first and last subject pixel of runs of at least 3 pixels (-1: none); `top` the
/// first row with one (-1: none).
void RowExtents(const std::vector<char>& mask, int w, int h, std::vector<int>* left,
                std::vector<int>* right, int* top);

struct SideSilhouette {
  std::vector<int> left, right;  ///< per row: first and last subject pixel, -1: none
  int top = -1, last = -1;       ///< first and last subject rows
};

/// False when the side photo shows no subject at least 20 rows high.
bool MeasureSideSilhouette(const Image& side, double threshold, SideSilhouette* s);
/// The same from a mask (row-major, width * height, non-zero: the subject).
bool SideSilhouetteFromMask(const std::vector<char>& mask, int w, int h, SideSilhouette* s);

/// The silhouette of the photo mirrored left to right (rows keep; first and last swap).
void MirrorSilhouette(int width, SideSilhouette* s);

// ---- person_mask.cc

/// True when the photo's border is a plain backdrop: at least 90 % of its pixels lie within
/// `threshold` (RGB distance) of their median colour. ForegroundMask serves such photos.
bool PlainBackdrop(const Image& img, double threshold);

/// Where the person's face is, for seeding the segmentation (pixels of the photo).
struct PersonSeed {
  enum class Kind { kFront, kProfileNoseLeft, kProfileNoseRight };
  Kind kind = Kind::kFront;
  /// Front: a box about the whole head's width around the face (FrontSeed); profile: the
  /// profile cascade's box (the face from the nose tip back toward the ear, brow to chin).
  Eigen::Vector4d box = Eigen::Vector4d::Zero();  ///< left, top, width, height
  double chin_row = 0;                            ///< where the chin is expected
};

/// The front seed from the 68 landmarks.
PersonSeed FrontSeed(const std::array<Eigen::Vector2d, 68>& landmarks);

/// The person (head, hair, neck; the garment and anything more than a neck's length below the
/// chin left out) against any background: OpenCV's GrabCut at a working size of at most 640
/// pixels, seeded from the face, then only the part connected to the face, brought back to the
/// photo's size. One channel, 1 on the person. Empty when GrabCut cannot run (no background
/// left around the face).
Image PersonMask(const Image& img, const PersonSeed& seed);

/// A one-channel mask image as ForegroundMask's row-major flags.
std::vector<char> MaskPixels(const Image& mask);

// ---- photo_rotation.cc

/// The photo turned by -degrees about `center` (bilinear; outside pixels repeat the border, which
/// is backdrop in a head photo).
Image Rotate(const Image& img, const Eigen::Vector2d& center, double degrees);

/// Where the point `q` of the input lands in Rotate(img, center, degrees).
Eigen::Vector2d Turned(const Eigen::Vector2d& q, const Eigen::Vector2d& center, double degrees);

/// The focal length in pixels of a photo `width` x `height` taken with a lens of `focal_35mm`
/// (35 mm equivalent: the full frame's diagonal, 43.27 mm, is the photo's); 0 stays 0.
double FocalPixels(double focal_35mm, int width, int height);

// ---- pose_fits.cc

/// Head roll in the front photo (degrees), from the landmark pairs that are level on an upright
/// face (eye corners, brow ends, nose wings, mouth corners, jaw points): a robust (Huber, 2 px)
/// least-squares fit with Ceres.
double EstimateRollDegrees(const std::array<Eigen::Vector2d, 68>& landmarks);

/// A front landmark row and the profile mark that pairs with it.
struct HeightPair {
  std::string name;
  double front_row;      ///< pixels of the front photo (bias taken off)
  Eigen::Vector2d side;  ///< pixels of the side photo
  double bias_mm;        ///< the calibration's front - side height difference for this pair
};

struct HeightFit {
  double a = 0, k = 1;  ///< front row = a + k * side row (of the side photo turned by the pitch)
  double pitch_degrees = 0;
};

/// Front rows against the side rows of the pairs: a + k v'(phi), v' the side row turned by phi
/// about the nose tip `nose` (Ceres, Huber loss, from the top of the head and the nose tip).
/// `fit_pitch` false: phi stays 0.
HeightFit FitSideHeights(const std::vector<HeightPair>& pairs, const Eigen::Vector2d& nose,
                         bool fit_pitch);

// ---- profile_marks.cc

/// The front landmark rows that pair with profile marks (iBUG numbering), in the order "top",
/// "nasion", "nose_tip", "subnasale", "upper_lip", "stomion", "lower_lip", "chin".
std::vector<std::pair<std::string, double>> FrontRowsOfMarks(const FrontMeasurements& f);

/// Profile marks (SideMeasurements::marks) from the front edge of the side silhouette (nose
/// toward image left). `face_box`: the profile cascade's face (zero: none), which bounds the rows
/// of the nose tip. False when no nose tip is found.
bool FindProfileMarks(const SideSilhouette& s, const FrontMeasurements& front,
                      const Eigen::Vector4i& face_box,
                      std::map<std::string, Eigen::Vector2d>* marks);

// ---- view_frames.cc

/// The front silhouette's rows and the front frame (the generic head's top-to-chin height over
/// the photo's, origin at the face's midline, y0 at the chin), on r->front and its landmarks.
Status MeasureFrontFrame(const GenericHead& head, double background_threshold, NormalizedPhotos* r);

/// The profile cascade's best face on the side photo (as given, or mirrored): its box in the
/// pixels of the photo as searched (the mirrored photo's when mirrored) and its weight (0: none,
/// or the cascade is off).
struct ProfileFace {
  Eigen::Vector4i box = Eigen::Vector4i::Zero();
  double weight = 0;
};

/// The side photo (RGB) made to face left, its pitch against the front photo undone, and its
/// frame fitted to the front frame's heights (r->front_m and r->front_frame measured, r->side_m's
/// photo_scale set): r->side, r->side_m, r->side_frame, r->side_coverage, r->has_side and the
/// side's warnings, written only on success (on an error *r is as it was given).
/// `focal_35mm`: the side camera's (PhotoCameras; 0: orthographic).
Status NormalizeSide(const NormalizeOptions& options, const NormalizeCalibration& calibration,
                     double focal_35mm, Image side, const ProfileFace& as_is,
                     const ProfileFace& mirrored, NormalizedPhotos* r);

}  // namespace headclone::normalize
