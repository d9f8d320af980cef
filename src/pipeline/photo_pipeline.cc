#include "pipeline/photo_pipeline.h"

#include <chrono>
#include <future>

#include <spdlog/spdlog.h>

#include "core/stopwatch.h"
#include "pipeline/photo_silhouettes.h"
#include "render/studio_photos.h"
#include "texture/iris_tint.h"

namespace headclone {
namespace {

// The eyeballs' texture in the iris colour the front photo shows (the mean over the open eyes
// that show one); the generic head's where no eye does.
void TintEyes(const std::array<EyeAperture, 2>& eyes, Mesh* mesh) {
  Eigen::Vector3d rgb = Eigen::Vector3d::Zero();
  int seen = 0;
  for (const EyeAperture& a : eyes)
    if (a.iris_seen) rgb += a.iris_rgb, ++seen;
  const int part = mesh->FindPart("eye_l");
  if (seen == 0 || part < 0) return;
  const int material = mesh->parts[part].material;
  if (material < 0) return;
  TintIris(rgb / seen, &mesh->materials[material].texture);
}

}  // namespace

double MeasureYawDegrees(const NormalizedPhotos& photos, double depth_scale,
                         const std::vector<std::pair<double, double>>& lever) {
  const auto& L = photos.front_m.landmarks;
  const ViewFrame& ff = photos.front_frame;
  if (lever.size() < 2 || !(depth_scale > 0)) return 0;
  const double nose_x = ff.ToModel(L[30]).x();
  const int from = static_cast<int>(std::min(L[36].y(), L[45].y()));
  const int to = static_cast<int>(std::max(L[48].y(), L[54].y()));
  std::vector<double> angles;
  for (int row = std::max(from, 0); row <= std::min(to, ff.height - 1); ++row) {
    const int l = photos.front_m.left_edge[row], r = photos.front_m.right_edge[row];
    if (l < 0 || r <= l) continue;
    const Eigen::Vector2d mid = ff.ToModel({0.5 * (l + r + 1), row + 0.5});
    // The lever at this height (generic mm: the frame's y is the generic head's).
    auto it = std::lower_bound(lever.begin(), lever.end(), std::make_pair(mid.y(), -1e300));
    if (it == lever.begin() || it == lever.end()) continue;
    const auto& [y0, l0] = *(it - 1);
    const auto& [y1, l1] = *it;
    const double arm = depth_scale * (l0 + (l1 - l0) * (mid.y() - y0) / (y1 - y0));
    if (arm < 20) continue;
    angles.push_back(std::asin(std::clamp((nose_x - mid.x()) / arm, -0.5, 0.5)));
  }
  if (angles.size() < 5) return 0;
  std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
  return angles[angles.size() / 2] * 180 / M_PI;
}

Status PhotoPipelineOptions::Check() const {
  if (!(yaw_correction_degrees >= 0 && yaw_correction_degrees <= 45))
    return Status::InvalidArgument("yaw_correction_degrees must be in 0..45");
  Status s = normalize.Check();
  if (s.ok()) s = cameras.Check();
  if (s.ok()) s = features.Check();
  if (s.ok()) s = points.Check();
  if (s.ok()) s = dffd.Check();
  if (s.ok()) s = texture.Check();
  if (s.ok()) s = proportions.Check();
  if (s.ok()) s = silhouettes.Check();
  return s;
}

namespace {

// Per generic height (mm, 2 mm apart, from below the mouth to above the eyes): how far behind the
// nose tip the generic head's widest points lie (PhotoPipeline::silhouette_lever_).
std::vector<std::pair<double, double>> SilhouetteLever(const GenericHead& head) {
  std::vector<std::pair<double, double>> lever;
  const Eigen::Vector3d nose = head.PointPosition(head.FindPoint("nose_tip"));
  const double top = head.PointPosition(head.FindPoint("eye_outer_corner_l")).y() + 10;
  const double bottom = head.PointPosition(head.FindPoint("lip_corner_l")).y() - 10;
  for (double y = bottom; y <= top; y += 2) {
    double lo = 1e300, hi = -1e300, z_lo = 0, z_hi = 0;
    for (int v = 0; v < head.mesh.num_vertices(); ++v) {
      if (std::abs(head.mesh.V(v, 1) - y) > 2) continue;
      if (head.mesh.V(v, 0) < lo) lo = head.mesh.V(v, 0), z_lo = head.mesh.V(v, 2);
      if (head.mesh.V(v, 0) > hi) hi = head.mesh.V(v, 0), z_hi = head.mesh.V(v, 2);
    }
    if (hi > lo) lever.emplace_back(y, nose.z() - 0.5 * (z_lo + z_hi));
  }
  return lever;
}

}  // namespace

Status PhotoPipeline::Create(const GenericHead& head, const PhotoPipelineOptions& options,
                             std::unique_ptr<PhotoPipeline>* out) {
  Status s = options.Check();
  if (!s.ok()) return s;
  std::unique_ptr<PhotoPipeline> p(new PhotoPipeline);
  p->head_ = &head;
  p->options_ = options;
  // The landmark model takes most of a second to load: it loads on a second thread while this
  // one prepares the DFFD weights and the calibration.
  const auto t0 = std::chrono::steady_clock::now();
  double models_s = 0;
  std::future<Status> models = std::async(std::launch::async, [&] {
    const Status m = PhotoNormalizer::Create(options.normalize, &p->normalizer_);
    models_s = Since(t0);
    return m;
  });
  auto t = t0;
  auto lap = [&](const char* part) {
    p->create_seconds_[part] = Since(t);
    t = std::chrono::steady_clock::now();
  };
  s = HeadFitter::Create(head, options.dffd, &p->fitter_);
  if (s.ok()) s = SilhouetteFit::Create(head.mesh, options.silhouettes, &p->silhouette_fit_);
  lap("dffd");
  if (s.ok()) {
    p->silhouette_lever_ = SilhouetteLever(head);
    s = PhotoTexturer::Create(head, options.texture, &p->texturer_);
  }
  if (s.ok()) s = OffscreenRenderer::Create(&p->renderer_);
  lap("renderer");
  if (s.ok()) p->calibration_loaded_ = p->LoadCalibration();
  lap("calibration_file");
  // Else the calibration on the generic head's own photos (the studio set-up of
  // render/studio_photos).
  SubjectPhotos photos;
  if (s.ok() && !p->calibration_loaded_)
    s = RenderSubjectPhotos(p->renderer_.get(), head.mesh, 1024, &photos);
  lap("calibration_render");
  const Status m = models.get();  // joined before any return: the thread writes into p
  p->create_seconds_["models"] = models_s;
  p->create_seconds_["waiting_for_models"] = Since(t);
  t = std::chrono::steady_clock::now();
  if (!s.ok()) return s;
  if (!m.ok()) return m;
  if (!p->calibration_loaded_ && !(s = p->Calibrate(photos)).ok()) return s;
  p->normalizer_->SetCalibration(p->calibration_.normalize);
  p->normalizer_->SetCameras(options.cameras);  // from now on: the user's photos
  lap("calibration");
  *out = std::move(p);
  return Status::Ok();
}

std::string PhotoPipeline::calibration_key() const {
  return CalibrationKey(renderer_->RendererName(), options_.normalize, options_.features);
}

bool PhotoPipeline::LoadCalibration() {
  const std::string& path = options_.calibration_file;
  if (path.empty()) return false;
  bool found = false;
  const Status s = ReadCalibrationFile(path, *head_, calibration_key(), &calibration_, &found);
  if (!s.ok()) {
    spdlog::warn(
        "{}; calibrating on the generic head's own photos instead (a few seconds; the "
        "build writes the file)",
        s.message());
  } else if (!found) {
    spdlog::debug(
        "{} holds no calibration for these options; calibrating on the generic head's "
        "own photos",
        path);
  }
  return found;
}

Status PhotoPipeline::Calibrate(const SubjectPhotos& photos) {
  const GenericHead& head = *head_;
  NormalizedPhotos normalized;
  Status s = normalizer_->Normalize(head, photos.front, photos.side, &normalized);
  if (!s.ok())
    return Status::ProcessingError("calibration on the generic head failed: " + s.message());
  // The heights of the profile marks against the front landmarks: what the generic head's own
  // photos show is the definitions' difference, taken off every later side frame.
  calibration_.normalize.side_height_bias_mm = normalized.side_m.height_residual_mm;
  normalizer_->SetCalibration(calibration_.normalize);
  // The same photos again: the face is where the detector found it the first time.
  const Eigen::Vector4i face = normalized.front_m.face_box;
  const bool upright = !normalized.front_m.roll_corrected;
  s = normalizer_->Normalize(head, photos.front, photos.side, &normalized,
                             upright ? &face : nullptr);
  if (!s.ok())
    return Status::ProcessingError("calibration on the generic head failed: " + s.message());
  DetectedFeatures detected;
  if (!(s = DetectPhotoFeatures(head, normalized, &detected, options_.features)).ok()) return s;
  calibration_.detection = CalibrateDetection(head, normalized, detected);
  // Where the cameras truly saw the feature points, in the frames' millimetres, against where
  // the 3D stage puts them there (pixel_frame.h): the generic head's points brought back from
  // its own space into the frames.
  std::vector<FeatureObservation> obs = detected.Observations(normalized, &calibration_.detection);
  UndoPerspective(head, normalized, &obs);
  PhotoHead built;
  if (!(s = Points(obs, &built)).ok()) return s;
  std::vector<Eigen::Vector2d> front_model, front_seen, side_model, side_seen;
  for (size_t i = 0; i < head.points.size(); ++i) {
    const Eigen::Vector3d g = head.PointPosition(static_cast<int>(i));
    const Eigen::Vector3d m = built.to_generic.Invert(g.transpose()).row(0).transpose();
    front_model.emplace_back(m.x(), m.y());
    front_seen.push_back(normalized.front_frame.ToModel(photos.front_camera.Project(g)));
    if (!normalized.has_side || normalized.side_m.pitch_corrected) continue;
    Eigen::Vector2d t = photos.side_camera.Project(g);
    if (normalized.side_frame.mirrored) t.x() = normalized.side.width - t.x();
    side_model.emplace_back(m.z(), m.y());
    side_seen.push_back(normalized.side_frame.ToModel(t));
  }
  if (!normalized.front_m.roll_corrected)
    calibration_.front_frame = FitFrameCorrection(front_model, front_seen);
  calibration_.side_frame = FitFrameCorrection(side_model, side_seen);
  // The generic head photographed square on: what the yaw measure reads there is its bias.
  calibration_.yaw_bias_degrees = MeasureYawDegrees(normalized, 1.0, silhouette_lever_);
  return Status::Ok();
}

Status PhotoPipeline::Clone(std::unique_ptr<PhotoPipeline>* out, int render_display) const {
  std::unique_ptr<PhotoPipeline> p(new PhotoPipeline);
  p->head_ = head_;
  p->options_ = options_;
  p->fitter_ = fitter_;
  p->silhouette_fit_ = silhouette_fit_;
  p->texturer_ = texturer_;
  p->calibration_ = calibration_;
  p->calibration_loaded_ = calibration_loaded_;
  p->silhouette_lever_ = silhouette_lever_;
  Status s = normalizer_->Clone(&p->normalizer_);
  if (s.ok()) s = OffscreenRenderer::Create(&p->renderer_, render_display);
  if (!s.ok()) return s;
  *out = std::move(p);
  return Status::Ok();
}

Status PhotoPipeline::Detect(const Image& front, const Image& side, PhotoHead* r,
                             PhotoInput* failed) const {
  const auto t = std::chrono::steady_clock::now();
  Status s = Normalize(front, side, &r->photos, nullptr, failed);
  if (!s.ok()) return s;
  r->seconds["normalize"] = Since(t);
  return DetectFeatures(r);  // `failed` stays kFront
}

Status PhotoPipeline::Normalize(const Image& front, const Image& side, NormalizedPhotos* photos,
                                const Eigen::Vector4i* face_box, PhotoInput* failed) const {
  return normalizer_->Normalize(*head_, front, side, photos, face_box, failed);
}

std::vector<PhotoNormalizer::Face> PhotoPipeline::FindFaces(const Image& image) const {
  return normalizer_->FindFaces(image);
}

Status PhotoPipeline::DetectFeatures(PhotoHead* r) const {
  const auto t = std::chrono::steady_clock::now();
  Status s = DetectPhotoFeatures(*head_, r->photos, &r->features, options_.features);
  if (!s.ok()) return s;
  r->seconds["features"] = Since(t);
  return Status::Ok();
}

std::vector<FeatureObservation> PhotoPipeline::Observations(const PhotoHead& r) const {
  std::vector<FeatureObservation> obs = r.features.Observations(r.photos, &calibration_.detection);
  UndoPerspective(*head_, r.photos, &obs);
  return obs;
}

Eigen::Vector2d PhotoPipeline::CalibratedPixel(const NormalizedPhotos& photos,
                                               const DetectedPoint& d, int index, View view) const {
  const ViewPoint& v = d.view(view);
  if (calibration_.detection.empty() || OperatorSource(v.source) ||
      v.source == PointSource::kWireframe)
    return v.px;
  const bool side = view == View::kSide;
  const ViewFrame& frame = side ? photos.side_frame : photos.front_frame;
  return frame.ToPixel(frame.ToModel(v.px) -
                       (side ? calibration_.detection.side : calibration_.detection.front)[index]);
}

void PhotoPipeline::Deform(PhotoHead* r) const {
  const auto t = std::chrono::steady_clock::now();
  r->mesh = fitter_.Fit(r->fitted_points);
  r->seconds["deform"] = Since(t);
}

void PhotoPipeline::FitSilhouettes(PhotoHead* r) const {
  const auto t = std::chrono::steady_clock::now();
  const std::vector<SilhouetteView> views =
      PhotoSilhouetteViews(*head_, r->photos, r->front_pixels, r->side_pixels, r->to_generic,
                           r->fitted_points, r->proportions);
  if (!options_.fit_silhouettes) {
    r->silhouettes = silhouette_fit_.Measure(views, r->mesh.V);
    r->seconds["silhouettes"] = Since(t);
    return;
  }
  // The points measured inside the outlines (landmarks, snakes), placed by an operator or
  // predicted keep their place; those the silhouettes gave are the fit's own to place (their
  // calibrated positions need not lie on the outline where it curves).
  std::vector<int> anchors;
  for (size_t i = 0; i < r->features.points.size() && i < head_->points.size(); ++i) {
    const DetectedPoint& d = r->features.points[i];
    auto outline = [](const ViewPoint& v) {
      return v.source == PointSource::kSilhouette || v.source == PointSource::kProfile;
    };
    if (!outline(d.front) && !outline(d.side)) anchors.push_back(head_->points[i].vertex);
  }
  silhouette_fit_.Apply(views, anchors, &r->mesh.V, &r->silhouettes);
  fitter_.KeepLidsClear(&r->mesh.V);
  r->seconds["silhouettes"] = Since(t);
}

Status PhotoPipeline::Run(const Image& front, const Image& side, PhotoHead* out,
                          PhotoInput* failed) const {
  PhotoHead r;
  Status s = Detect(front, side, &r, failed);
  if (s.ok()) s = Rebuild(&r);  // `failed` stays kFront
  if (!s.ok()) return s;
  *out = std::move(r);
  return Status::Ok();
}

Status PhotoPipeline::RunWithFeatures(const Image& front, const Image& side,
                                      const DetectedFeatures& features, PhotoHead* out,
                                      PhotoInput* failed) const {
  PhotoHead r;
  const auto t = std::chrono::steady_clock::now();
  Status s = Normalize(front, side, &r.photos, nullptr, failed);
  if (!s.ok()) return s;
  r.seconds["normalize"] = Since(t);
  // Given points (an edited features.json) must lie on or near their photos: a point more than a
  // photo's size outside it is a broken file, not an edit.
  for (size_t i = 0; i < features.points.size(); ++i) {
    const DetectedPoint& d = features.points[i];
    auto outside = [](const Eigen::Vector2d& px, const Image& im) {
      return px.x() < -im.width || px.x() > 2.0 * im.width || px.y() < -im.height ||
             px.y() > 2.0 * im.height;
    };
    const char* view = d.front.seen && outside(d.front.px, r.photos.front) ? "front"
                       : d.side.seen && r.photos.has_side && outside(d.side.px, r.photos.side)
                           ? "side"
                           : nullptr;
    if (view) {
      if (failed) *failed = PhotoInput::kFeatures;
      return Status::InputError("features: point '" + head_->points[i].name +
                                "' lies far outside the " + view + " photo");
    }
  }
  r.features = features;
  r.features.eyes = MeasureEyes(r.photos);  // features.json does not carry them
  if (!(s = Rebuild(&r)).ok()) return s;    // `failed` stays kFront
  *out = std::move(r);
  return Status::Ok();
}

Status PhotoPipeline::Rebuild(PhotoHead* result, const PhotoTexturer* texturer,
                             bool preview) const {
  PhotoHead& r = *result;
  auto t = std::chrono::steady_clock::now();
  // Head roll and the side photo's pitch were undone in the normalization (the photos turned);
  // the turn about the vertical axis is undone here, on the points.
  r.yaw_corrected = false;
  std::vector<FeatureObservation> obs = Observations(r);
  Status s = Points(obs, &r);
  if (!s.ok()) return s;
  // A head turned about the vertical axis (paper 2.3: the views are never quite orthogonal):
  // the front photo saw x' = m + (x - m) cos(psi) + (z - z_nose) sin(psi); its x values are
  // turned back with the depths of the first build, and the points built again.
  r.yaw_degrees = MeasureYawDegrees(r.photos, r.points3d.depth_scale, silhouette_lever_) -
                  calibration_.yaw_bias_degrees;
  if (r.photos.has_side && std::abs(r.yaw_degrees) > options_.yaw_correction_degrees) {
    const double psi = r.yaw_degrees * M_PI / 180, m = r.points3d.midline_x;
    const double z_nose = r.points3d.points(head_->FindPoint("nose_tip"), 2);
    for (size_t i = 0; i < obs.size(); ++i) {
      if (!obs[i].in_front) continue;
      const double dz = r.points3d.points(i, 2) - z_nose;
      obs[i].front.x() = m + (obs[i].front.x() - m - dz * std::sin(psi)) / std::cos(psi);
    }
    if (!(s = Points(obs, &r)).ok()) return s;
    r.yaw_corrected = true;
    r.points3d.warnings.push_back("head turned by " + std::to_string(r.yaw_degrees) +
                                  " degrees about the vertical axis; turned back");
  }
  // Parts a photo could not show, or showed outside the range of real heads: predicted.
  r.proportions =
      CheckHeadProportions(*head_, r.photos, r.points3d.points, options_.proportions, &obs);
  if (!r.proportions.predicted.empty()) {
    if (!(s = Points(obs, &r)).ok()) return s;
    for (const auto& w : r.proportions.warnings) r.points3d.warnings.push_back(w);
  }
  r.seconds["points"] = Since(t);
  // What maps the head back into the photos from here on (pixel_frame.h).
  r.front_pixels = PixelFrame(r.photos.front_frame, calibration_.front_frame);
  r.side_pixels = PixelFrame(r.photos.side_frame, calibration_.side_frame);
  Deform(&r);
  if (!preview) FitSilhouettes(&r);
  if (!(s = Texture(&r, texturer)).ok()) return s;
  TintEyes(r.features.eyes, &r.mesh);
  r.warnings = r.photos.warnings;
  for (const auto& w : r.points3d.warnings) r.warnings.push_back(w);
  const bool right = r.features.eyes[0].closed, left = r.features.eyes[1].closed;
  if (right || left)
    r.warnings.push_back(std::string("front photo: the ") +
                         (right && left ? "eyes are"
                          : right       ? "right eye is"
                                        : "left eye is") +
                         " closed, so the clone's lids are closed; its eyeballs and their iris "
                         "colour are the generic head's");
  return Status::Ok();
}

Status PhotoPipeline::Points(const std::vector<FeatureObservation>& observations, PhotoHead* r,
                             const FeaturePoints3dOptions* options) const {
  Status s = BuildFeaturePoints3d(*head_, observations, options ? *options : options_.points,
                                  &r->points3d);
  if (!s.ok()) return s;
  // Global scale and translation into the generic head's space (paper 2.3).
  Eigen::MatrixXd G(head_->points.size(), 3);
  for (size_t i = 0; i < head_->points.size(); ++i)
    G.row(i) = head_->PointPosition(static_cast<int>(i)).transpose();
  r->to_generic = FitScaleTranslation(r->points3d.points, G);
  r->fitted_points = r->to_generic.Apply(r->points3d.points);
  return Status::Ok();
}

Status PhotoPipeline::Texture(PhotoHead* result, const PhotoTexturer* texturer) const {
  PhotoHead& r = *result;
  const auto t = std::chrono::steady_clock::now();
  Status s = (texturer ? *texturer : texturer_)
                 .Apply(r.photos, r.front_pixels, r.side_pixels, r.points3d.points, r.mesh,
                        r.to_generic, &r.texture);
  if (!s.ok()) return s;
  r.mesh = std::move(r.texture.mesh);
  r.texture.mesh = Mesh();
  r.seconds["texture"] = Since(t);
  return Status::Ok();
}

Mesh HeadInPhotoFrame(const PhotoHead& r) {
  Mesh m = r.mesh;
  m.V = r.to_generic.Invert(m.V);
  return m;
}

Camera PhotoCamera(const PhotoHead& r, View view) {
  // The frames as the photos' pixels see the head (those of the measurements before the
  // pipeline sets them).
  const bool set = r.front_pixels.width > 0;
  const ViewFrame& fr = view == View::kFront ? (set ? r.front_pixels : r.photos.front_frame)
                                             : (set ? r.side_pixels : r.photos.side_frame);
  Camera cam;
  cam.width = fr.width, cam.height = fr.height;
  cam.rotation = ViewRotation(view);
  cam.pixels_per_unit = 1 / fr.mm_per_pixel;
  const Eigen::Vector2d c = fr.ToModel({fr.width / 2.0, fr.height / 2.0});
  cam.center =
      view == View::kFront ? Eigen::Vector3d(c.x(), c.y(), 0) : Eigen::Vector3d(0, c.y(), c.x());
  return cam;
}

Status RerenderInPhotoView(OffscreenRenderer* renderer, const PhotoHead& result, View view,
                           Image* render, Image* skin_mask) {
  const Mesh m = HeadInPhotoFrame(result);
  const Camera cam = PhotoCamera(result, view);
  RenderOptions flat;
  flat.ambient = 1, flat.diffuse = 0;
  RenderResult rr;
  Status s = renderer->Render(m, cam, flat, &rr);
  if (!s.ok()) return s;
  *render = std::move(rr.color);
  return SkinFacingMask(renderer, m, cam, 2, skin_mask);
}

Status SkinFacingMask(OffscreenRenderer* renderer, const Mesh& head, const Camera& camera,
                      int erosion, Image* mask) {
  const int skin = head.FindPart("skin");
  if (skin < 0) return Status::InvalidArgument("the head has no skin part");
  Mesh m = head;
  m.C.resize(0, 3);
  m.materials.assign(1, Material());
  m.materials[0].base_color = {0, 0, 0};
  Material white;
  white.name = "skin";
  white.base_color = {1, 1, 1};
  m.materials.push_back(white);
  for (size_t p = 0; p < m.parts.size(); ++p) m.parts[p].material = static_cast<int>(p) == skin;
  RenderOptions head_on;
  head_on.ambient = 0, head_on.diffuse = 1, head_on.light_direction = {0, 0, 1};
  head_on.background = {0, 0, 0};
  RenderResult rr;
  Status s = renderer->Render(m, camera, head_on, &rr);
  if (!s.ok()) return s;
  Image out(rr.width, rr.height, 1, 0.f);
  for (int y = erosion; y + erosion < rr.height; ++y) {
    for (int x = erosion; x + erosion < rr.width; ++x) {
      bool in = true;
      for (int dy = -erosion; dy <= erosion && in; ++dy)
        for (int dx = -erosion; dx <= erosion && in; ++dx)
          in = rr.color.at(x + dx, y + dy, 1) > 0.35f;
      out.at(x, y, 0) = in ? 1.f : 0.f;
    }
  }
  *mask = std::move(out);
  return Status::Ok();
}

}  // namespace headclone
