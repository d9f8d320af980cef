#pragma once
// The photo path end to end (paper 2.1-2.3.1): normalize the two photos, detect the feature
// points, build the 3D points, bring them into the generic head's space by scale and
// translation, deform the generic head by the Dirichlet FFD (eyes and teeth restored), and
// texture it with the mosaic of the two photos (paper 2.4).
// Models (landmarks, Sibson weights) are prepared once and reused for every photo pair.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/generic_head.h"
#include "deform/dirichlet_ffd.h"
#include "deform/head_fitter.h"
#include "deform/silhouette_fit.h"
#include "features/photo_features.h"
#include "normalize/photo_normalize.h"
#include "pipeline/calibration_file.h"
#include "pipeline/head_proportions.h"
#include "points/feature_points_3d.h"
#include "render/offscreen_renderer.h"
#include "texture/photo_texture.h"

namespace headclone {

struct SubjectPhotos;

struct PhotoPipelineOptions {
  /// Heads turned about the vertical axis by more than this (degrees) have their front x values
  /// turned back before the 3D points are built again (MeasureYawDegrees).
  double yaw_correction_degrees = 3.0;
  NormalizeOptions normalize;
  /// The cameras of the photos the pipeline runs on (the calibration's own renders are
  /// orthographic whatever this says).
  PhotoCameras cameras;
  FeatureDetectionOptions features;
  FeaturePoints3dOptions points;
  DirichletFfdOptions dffd;
  PhotoTextureOptions texture;
  HeadProportionOptions proportions;
  /// After the DFFD, the head's outlines fitted densely onto the photos' silhouettes
  /// (deform/silhouette_fit.h): the outline distance halves, the vertex error of synthetic
  /// subjects is about unchanged and the LPS scan's surface error falls a little
  /// (docs/photo_path.md, "Dense silhouettes"). Off, the distances are still measured
  /// (PhotoHead::silhouettes).
  bool fit_silhouettes = true;
  SilhouetteFitOptions silhouettes;
  /// The calibration on the generic head's own photos, as the build wrote it
  /// (calibration_file.h): loaded when it holds one for this head, renderer and these options.
  /// Otherwise, and when empty, Create calibrates in the process (a few seconds); a file that
  /// is missing, unreadable or made for another generic head is said in a warning first.
  std::string calibration_file = DefaultCalibrationFile();
  Status Check() const;
};

struct PhotoHead {
  Mesh mesh;  ///< the deformed generic head, textured from the photos, generic mm space
  NormalizedPhotos photos;
  DetectedFeatures features;
  FeaturePoints3dResult points3d;  ///< in the photos' frames
  Eigen::MatrixXd fitted_points;   ///< #points by 3 in the generic head's space
  Similarity to_generic;
  PhotoTextureResult texture;  ///< the mosaic and its figures (texture.mesh is moved to mesh)
  /// The photos' frames as their pixels see the head (pixel_frame.h: PixelFrame with the
  /// calibration's corrections), set once the points are built: what maps the head back into the
  /// photos (the texture's look-ups, PhotoCamera, the silhouettes). The frames in `photos` stay
  /// those the detections are measured in.
  ViewFrame front_pixels, side_pixels;
  std::map<std::string, double> seconds;  ///< per stage
  std::vector<std::string> warnings;
  /// Head turn about the vertical axis (degrees; positive: toward the subject's left, image
  /// right in the front photo) and whether the front points were turned back.
  double yaw_degrees = 0;
  bool yaw_corrected = false;
  /// The head's measured proportions, and the parts predicted instead of measured.
  HeadProportions proportions;
  /// The outline distances to the photos' silhouettes, before and after the silhouette fit (the
  /// same when it is off).
  SilhouetteFitSummary silhouettes;
};

/// Creation also calibrates the detectors against the generic head's own point definitions: it
/// loads the calibration from PhotoPipelineOptions::calibration_file, or else photographs the
/// generic head (offscreen) and runs the detection on it.
class PhotoPipeline {
 public:
  static Status Create(const GenericHead& head, const PhotoPipelineOptions& options,
                       std::unique_ptr<PhotoPipeline>* pipeline);
  /// Another pipeline for another thread: its own renderer (EGL context, current on the calling
  /// thread, on EGL display `render_display`: see OffscreenRenderer::Displays) and detector
  /// copies; the DFFD weights and the calibration are copied, not redone.
  Status Clone(std::unique_ptr<PhotoPipeline>* pipeline, int render_display = 0) const;
  /// `side` may be empty (front only: depth from the typical-face relation, with a warning).
  /// On an error, `failed` (when given) is set to the input it is about: the side photo when its
  /// normalization failed, the front photo otherwise (every later stage builds on it).
  Status Run(const Image& front, const Image& side, PhotoHead* result,
             PhotoInput* failed = nullptr) const;
  /// As Run, with the feature points given (an edited features.json) instead of detected: only
  /// normalization (for the frames) and the later stages run. `failed` as for Run, or kFeatures
  /// when a given point lies far outside its photo.
  Status RunWithFeatures(const Image& front, const Image& side, const DetectedFeatures& features,
                         PhotoHead* result, PhotoInput* failed = nullptr) const;
  /// The first stages of Run: normalization and feature detection (result.photos, .features);
  /// `failed` as for Run.
  Status Detect(const Image& front, const Image& side, PhotoHead* result,
                PhotoInput* failed = nullptr) const;
  /// Normalization alone (PhotoNormalizer::Normalize with the pipeline's calibration, `failed`
  /// as there). `face_box`, when the caller knows where the one face is in `front` (a rendered
  /// scan), replaces the face detector.
  Status Normalize(const Image& front, const Image& side, NormalizedPhotos* photos,
                   const Eigen::Vector4i* face_box = nullptr, PhotoInput* failed = nullptr) const;
  /// Frontal faces in `image`, best first (PhotoNormalizer::FindFaces).
  std::vector<PhotoNormalizer::Face> FindFaces(const Image& image) const;
  /// Feature detection alone, on result->photos as they are: result->features.
  Status DetectFeatures(PhotoHead* result) const;
  /// What the 3D stage takes from result->features in result->photos: the detections
  /// corrected by the pipeline's calibration (DetectedFeatures::Observations).
  std::vector<FeatureObservation> Observations(const PhotoHead& result) const;
  /// Where the 3D stage takes `point` (the detection of head point `index`) to be in `view`
  /// (kFront or kSide), in that photo's pixels: its pixel corrected by the calibration as
  /// Observations does; an operator's point and a wireframe prediction stay where they are.
  Eigen::Vector2d CalibratedPixel(const NormalizedPhotos& photos, const DetectedPoint& point,
                                  int index, View view) const;
  /// The DFFD stage of Run: result->mesh, the generic head deformed onto result->fitted_points
  /// (eyes and teeth restored), untextured.
  void Deform(PhotoHead* result) const;
  /// The 3D stage of Run: result->points3d from the observations, the similarity into the
  /// generic head's space (result->to_generic) and the points there (result->fitted_points).
  /// `options` replaces the pipeline's own 3D-point options when given.
  Status Points(const std::vector<FeatureObservation>& observations, PhotoHead* result,
                const FeaturePoints3dOptions* options = nullptr) const;
  /// The last stage of Run: textures result->mesh from result->photos (result->points3d and
  /// .to_generic set), replacing the mesh by the textured one; by `texturer` when given (another
  /// texture size, say) instead of the pipeline's own.
  Status Texture(PhotoHead* result, const PhotoTexturer* texturer = nullptr) const;
  /// After Deform: result->silhouettes, the outline distances to the photos' silhouettes, and
  /// with PhotoPipelineOptions::fit_silhouettes the fit of result->mesh's outlines onto them
  /// (the lids kept clear of the eyeballs again).
  void FitSilhouettes(PhotoHead* result) const;
  /// The stages after detection, on result->photos and result->features as they are (an editor
  /// changed the features): 3D points, the turn about the vertical axis, similarity, DFFD, the
  /// silhouette fit and the texture (by `texturer` when given). `preview`: a head to look at
  /// while editing, which leaves the silhouette stage out (its measure and fit take 0.3-0.8 s,
  /// more than a stroke may; result->silhouettes stays empty).
  Status Rebuild(PhotoHead* result, const PhotoTexturer* texturer = nullptr,
                 bool preview = false) const;
  const GenericHead& head() const { return *head_; }
  const PhotoPipelineOptions& options() const { return options_; }
  /// The offscreen renderer the pipeline made for its calibration; callers reuse it for previews
  /// instead of creating another EGL context.
  OffscreenRenderer* renderer() const { return renderer_.get(); }
  /// Seconds Create spent per part: dffd (Sibson weights), renderer (EGL context),
  /// calibration_file (reading it), calibration_render and calibration (the generic head's own
  /// photos detected; 0 when the file had the calibration) one after the other; models (the
  /// detectors, loaded on a second thread meanwhile) and waiting_for_models (how long the first
  /// thread then still waited for them).
  const std::map<std::string, double>& create_seconds() const { return create_seconds_; }
  /// The calibration on the generic head's own photos, and whether it came from the file.
  const PhotoCalibration& calibration() const { return calibration_; }
  bool calibration_loaded() const { return calibration_loaded_; }
  /// What the calibration depends on besides the generic head (CalibrationKey of the
  /// pipeline's renderer and options): the calibration file's key for it.
  std::string calibration_key() const;

 private:
  const GenericHead* head_ = nullptr;
  PhotoPipelineOptions options_;
  std::unique_ptr<PhotoNormalizer> normalizer_;
  HeadFitter fitter_;
  SilhouetteFit silhouette_fit_;
  /// Per generic height (mm, from the eyes to the mouth, 2 mm apart): how far behind the nose tip
  /// the head's widest points lie (mm): the lever by which a turn moves the nose against the
  /// middle of the front silhouette.
  std::vector<std::pair<double, double>> silhouette_lever_;
  PhotoTexturer texturer_;
  PhotoCalibration calibration_;
  bool calibration_loaded_ = false;
  std::unique_ptr<OffscreenRenderer> renderer_;
  std::map<std::string, double> create_seconds_;
  /// Create's two ways to calibration_: from options_.calibration_file (false when it does not
  /// hold it; a broken or stale file is warned about), or on `photos` of the generic head, with
  /// the normalizer still set to orthographic cameras.
  bool LoadCalibration();
  Status Calibrate(const SubjectPhotos& photos);
};

/// The head's turn about the vertical axis in the front photo (degrees, sign as
/// PhotoHead::yaw_degrees): the nose tip against the middle of the front silhouette, row by row
/// between the eyes and the mouth, over the depth of the head's widest points behind the nose
/// (`lever`, generic mm by generic height, scaled by the measured depth scale); the median over
/// the rows. A symmetric head photographed square on gives 0.
double MeasureYawDegrees(const NormalizedPhotos& photos, double depth_scale,
                         const std::vector<std::pair<double, double>>& lever);

/// Re-rendering a result the way its photos saw it (texture fidelity, previews): the head moved
/// back into the photos' frame, and the orthographic camera of a normalized view (its size and
/// scale, centred like the photo). `view` is kFront or kSide.
Mesh HeadInPhotoFrame(const PhotoHead& result);
Camera PhotoCamera(const PhotoHead& result, View view);

/// The result re-rendered unlit (texture only) by PhotoCamera(result, view), and the mask of its
/// skin facing the camera (SkinFacingMask, eroded by 2 pixels): what texture fidelity compares
/// with the normalized photo of that view.
Status RerenderInPhotoView(OffscreenRenderer* renderer, const PhotoHead& result, View view,
                           Image* render, Image* skin_mask);

/// Pixels (one channel, 0/1) where `head`'s skin faces `camera` (cosine > 0.35; eyes, teeth and
/// hair excluded), eroded by `erosion` pixels: the region texture fidelity is measured over.
Status SkinFacingMask(OffscreenRenderer* renderer, const Mesh& head, const Camera& camera,
                      int erosion, Image* mask);

}  // namespace headclone
