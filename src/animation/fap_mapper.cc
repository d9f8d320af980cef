#include "animation/fap_mapper.h"

#include <algorithm>
#include <cmath>

#include "animation/expressions.h"
#include "animation/mpa_rig.h"

namespace headclone {

namespace {

Eigen::Vector3d AxisDirection(const std::string& axis) {
  const double s = axis[0] == '-' ? -1 : 1;
  const char c = axis.back();
  return s * (c == 'x'   ? Eigen::Vector3d::UnitX()
              : c == 'y' ? Eigen::Vector3d::UnitY()
                         : Eigen::Vector3d::UnitZ());
}

}  // namespace

Status FapMapper::Create(const GenericHead& g, FapMapper* mapper) {
  FapMapper m;
  m.generic_ = &g;
  m.num_mpas_ = static_cast<int>(g.mpas.size());
  MpaRig rig;
  Status s = MpaRig::Create(g, g.mesh, &rig);
  if (!s.ok()) return s;
  for (const FapMapping& f : g.fap_mappings) {
    const int mpa = rig.FindMpa(f.mpa), p = g.FindPoint(f.point);
    if (mpa < 0 || p < 0)
      return Status::InvalidArgument("FAP mapping " + f.fap_name + " is dangling");
    double gain;
    if (f.axis == "angle") {
      double angle = 0;
      for (const MpaRotation& r : g.mpas[mpa].rotations)
        angle = std::max(angle, std::abs(r.angle_degrees));
      if (angle <= 0) continue;
      gain = f.weight * 1e-5 / (angle * M_PI / 180);
    } else {
      const Eigen::MatrixXd dV = rig.MorphTarget(mpa);
      const double motion = dV.row(g.points[p].vertex).dot(AxisDirection(f.axis).transpose());
      if (std::abs(motion) < 1e-6) continue;  // the action does not move this point that way
      gain = f.weight * (g.fapu0.at(f.fapu + "0") / 1024.0) / motion;
    }
    m.terms_.push_back({f.fap, mpa, gain});
  }
  *mapper = std::move(m);
  return Status::Ok();
}

void FapMapper::Intensities(const FapStream& stream, int frame, Eigen::VectorXd* w) const {
  *w = Eigen::VectorXd::Zero(num_mpas_);
  for (const Term& t : terms_) {
    const double v = stream.values(frame, t.fap);
    if (!std::isnan(v)) (*w)[t.mpa] += t.gain * v;
  }
  const auto& e = stream.expression[frame];
  static const char* kNames[] = {"neutral", "joy",     "sadness", "anger",
                                 "fear",    "disgust", "surprise"};
  for (int k = 0; k < 2; ++k) {
    const int sel = e[2 * k], intensity = e[2 * k + 1];
    if (sel < 1 || sel > 6 || intensity <= 0) continue;
    Eigen::VectorXd pose;
    if (PoseIntensities(*generic_, kNames[sel], &pose)) *w += pose * (intensity / 63.0);
  }
}

Eigen::MatrixXd SampleFapStream(const FapMapper& mapper, const FapStream& stream) {
  Eigen::MatrixXd out;
  Eigen::VectorXd w;
  for (int f = 0; f < stream.num_frames(); ++f) {
    mapper.Intensities(stream, f, &w);
    if (f == 0) out.resize(stream.num_frames(), w.size());
    out.row(f) = w.transpose();
  }
  return out;
}

}  // namespace headclone
