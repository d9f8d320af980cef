#include "synth/random_subject.h"

#include <cmath>
#include <random>

namespace headclone {

Status RandomSubjectOptions::Check() const {
  if (!(variation >= 0 && variation <= 3))
    return Status::InvalidArgument("subject variation must be in [0, 3]");
  if (!(asymmetry_mm >= 0 && asymmetry_mm <= 5))
    return Status::InvalidArgument("subject asymmetry must be in [0, 5] mm");
  return Status::Ok();
}

Status SubjectGenerator::Create(const GenericHead& head, SubjectGenerator* g) {
  g->head_ = &head;
  return HeadFitter::Create(head, DirichletFfdOptions(), &g->fitter_);
}

Status SubjectGenerator::Make(unsigned seed, const RandomSubjectOptions& options,
                              RandomSubject* out) const {
  Status s = options.Check();
  if (!s.ok()) return s;
  const GenericHead& head = *head_;
  const Eigen::MatrixXd& controls = fitter_.controls();
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  RandomSubject subject;
  auto mode = [&](const char* name) {
    const double v = std::clamp(normal(rng), -2.5, 2.5) * options.variation;
    subject.modes[name] = v;
    return v;
  };
  // Relative spreads of adult faces (roughly one standard deviation each).
  const double size = 0.04 * mode("size");
  const double width = 0.04 * mode("head_width");
  const double face_length = 0.05 * mode("face_length");
  const double nose_length = 0.15 * mode("nose_protrusion");
  const double nose_width = 0.08 * mode("nose_width");
  const double jaw_width = 0.07 * mode("jaw_width");
  const double chin = 3.0 * mode("chin_protrusion");
  const double eyes = 1.5 * mode("eye_spacing");
  const double lips = 1.5 * mode("lip_fullness");
  const double brows = 2.0 * mode("brow_height");
  const double forehead = 0.06 * mode("forehead_slope");

  const int n = static_cast<int>(head.points.size());
  const int nasion = head.FindPoint("nasion");
  const double y_nasion = head.PointPosition(nasion).y();
  Eigen::MatrixXd D(n, 3);
  for (int i = 0; i < n; ++i) {
    const FeaturePoint& p = head.points[i];
    const Eigen::Vector3d g = controls.row(i).transpose();
    Eigen::Vector3d q = g;
    q.x() *= 1 + width;
    if (g.y() < y_nasion) q.y() = y_nasion + (g.y() - y_nasion) * (1 + face_length);
    if (p.group == "nose") {
      q.x() *= 1 + nose_width;
      q.z() += nose_length * std::max(0.0, g.z() - 95.0);
    }
    if (g.y() < -55 && g.z() > 0) q.x() *= 1 + jaw_width * std::min(1.0, (-55 - g.y()) / 25.0);
    if (p.group == "chin" || p.name == "chin_bottom" || p.name == "lip_lower_mid") q.z() += chin;
    if (p.group == "eyes") q.x() += (g.x() > 0 ? 1 : -1) * eyes;
    if (p.group == "mouth") q.z() += lips * (p.name.find("inner") == std::string::npos ? 1.0 : 0.6);
    if (p.group == "brows") q.y() += brows;
    if (g.y() > 30 && g.z() > 40) q.z() -= forehead * (g.y() - 30);
    q *= 1 + size;
    D.row(i) = (q - g).transpose();
  }
  // Asymmetry: a smooth field that shifts the subject's left side against the right (independent
  // noise per point would tear neighbouring points apart, e.g. the two lips).
  const Eigen::RowVector3d tilt(normal(rng), normal(rng), normal(rng));
  for (int i = 0; i < n; ++i) D.row(i) += options.asymmetry_mm * (controls(i, 0) / 70.0) * tilt;

  subject.mesh = fitter_.Fit(controls + D);  // eyes and teeth keep their shape
  subject.feature_points.resize(n, 3);
  for (int i = 0; i < n; ++i)
    subject.feature_points.row(i) = subject.mesh.V.row(head.points[i].vertex);
  *out = std::move(subject);
  return Status::Ok();
}

}  // namespace headclone
