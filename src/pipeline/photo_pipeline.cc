#include "pipeline/photo_pipeline.h"

#include <chrono>

#include "synth/subject_photos.h"

namespace headclone {

namespace {
double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

Status PhotoPipelineOptions::Check() const {
  Status s = normalize.Check();
  if (s.ok()) s = points.Check();
  if (s.ok()) s = dffd.Check();
  if (s.ok()) s = texture.Check();
  return s;
}

Status PhotoPipeline::Create(const GenericHead& head, const PhotoPipelineOptions& options,
                             std::unique_ptr<PhotoPipeline>* out) {
  Status s = options.Check();
  if (!s.ok()) return s;
  std::unique_ptr<PhotoPipeline> p(new PhotoPipeline);
  p->head_ = &head;
  p->options_ = options;
  if (!(s = PhotoNormalizer::Create(options.normalize, &p->normalizer_)).ok()) return s;
  if (!(s = HeadFitter::Create(head, options.dffd, &p->fitter_)).ok()) return s;
  if (!(s = PhotoTexturer::Create(head, options.texture, &p->texturer_)).ok()) return s;
  // Calibration on the generic head's own photos (the studio set-up of synth/subject_photos).
  if (!(s = OffscreenRenderer::Create(&p->renderer_)).ok()) return s;
  SubjectPhotos photos;
  if (!(s = RenderSubjectPhotos(p->renderer_.get(), head.mesh, 1024, &photos)).ok()) return s;
  NormalizedPhotos normalized;
  if (!(s = p->normalizer_->Normalize(head, photos.front, photos.side, &normalized)).ok()) {
    return Status::ProcessingError("calibration on the generic head failed: " + s.message());
  }
  DetectedFeatures detected;
  if (!(s = DetectPhotoFeatures(head, normalized, &detected)).ok()) return s;
  p->calibration_ = CalibrateDetection(head, normalized, detected);
  *out = std::move(p);
  return Status::Ok();
}

Status PhotoPipeline::Run(const Image& front, const Image& side, PhotoHead* out) const {
  PhotoHead r;
  auto t = std::chrono::steady_clock::now();
  Status s = normalizer_->Normalize(*head_, front, side, &r.photos);
  if (!s.ok()) return s;
  r.seconds["normalize"] = Since(t);
  t = std::chrono::steady_clock::now();
  if (!(s = DetectPhotoFeatures(*head_, r.photos, &r.features)).ok()) return s;
  r.seconds["features"] = Since(t);
  if (!(s = Finish(&r)).ok()) return s;
  *out = std::move(r);
  return Status::Ok();
}

Status PhotoPipeline::RunWithFeatures(const Image& front, const Image& side,
                                      const DetectedFeatures& features, PhotoHead* out) const {
  PhotoHead r;
  const auto t = std::chrono::steady_clock::now();
  Status s = normalizer_->Normalize(*head_, front, side, &r.photos);
  if (!s.ok()) return s;
  r.seconds["normalize"] = Since(t);
  r.features = features;
  if (!(s = Finish(&r)).ok()) return s;
  *out = std::move(r);
  return Status::Ok();
}

Status PhotoPipeline::Finish(PhotoHead* result) const {
  PhotoHead& r = *result;
  auto t = std::chrono::steady_clock::now();
  // Head roll is measured (report.json) but not corrected: the eye line's angle mixes the head's
  // roll with the face's own asymmetry, and levelling the points alone made clones worse.
  const std::vector<FeatureObservation> obs = r.features.Observations(r.photos, &calibration_);
  Status s = BuildFeaturePoints3d(*head_, obs, options_.points, &r.points3d);
  if (!s.ok()) return s;
  // Global scale and translation into the generic head's space (paper 2.3).
  Eigen::MatrixXd G(head_->points.size(), 3);
  for (size_t i = 0; i < head_->points.size(); ++i)
    G.row(i) = head_->PointPosition(static_cast<int>(i)).transpose();
  r.to_generic = FitScaleTranslation(r.points3d.points, G);
  r.fitted_points = r.to_generic.Apply(r.points3d.points);
  r.seconds["points"] = Since(t);
  t = std::chrono::steady_clock::now();
  r.mesh = fitter_.Fit(r.fitted_points);
  r.seconds["deform"] = Since(t);
  t = std::chrono::steady_clock::now();
  if (!(s = texturer_.Apply(r.photos, r.points3d.points, r.mesh, r.to_generic, &r.texture)).ok())
    return s;
  r.mesh = std::move(r.texture.mesh);
  r.texture.mesh = Mesh();
  r.seconds["texture"] = Since(t);
  r.warnings = r.photos.warnings;
  for (const auto& w : r.points3d.warnings) r.warnings.push_back(w);
  return Status::Ok();
}

}  // namespace headclone
