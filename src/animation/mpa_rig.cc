#include "animation/mpa_rig.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace headclone {

namespace {

Eigen::Vector3d PointOf(const GenericHead& g, const Mesh& head, const char* name) {
  return head.V.row(g.points[g.FindPoint(name)].vertex).transpose();
}

// The FAPU an action's displacements scale with: the unit of its first FAP mapping (ES if none).
std::string FapuOfMpa(const GenericHead& g, const std::string& mpa) {
  for (const FapMapping& f : g.fap_mappings)
    if (f.mpa == mpa && f.fapu != "AU") return f.fapu;
  return "ES";
}

// The muscle over region vertices `part` (indices into m.vertices) fitted on the generic head:
// its control-point displacements, and the relative RMS error with which it follows the table.
double FitMuscle(const GenericHead& g, const Mpa& m, const std::vector<int>& part,
                 Eigen::MatrixXd* dP) {
  std::vector<int> verts;
  std::vector<Eigen::Vector3d> D;
  for (int k : part) verts.push_back(m.vertices[k]), D.push_back(m.displacements[k]);
  const MuscleLattice box = RegionLattice(g.mesh.V, verts);
  *dP = FitControlPoints(box, g.mesh.V, verts, D);
  double err = 0, norm = 0;
  for (size_t r = 0; r < verts.size(); ++r) {
    const Eigen::Vector3d got =
        (MuscleBasis(box, g.mesh.V.row(verts[r]).transpose()) * *dP).transpose();
    err += (got - D[r]).squaredNorm();
    norm += D[r].squaredNorm();
  }
  return norm > 0 ? std::sqrt(err / norm) : 0.0;
}

// The region's parts, one muscle each (indices into m.vertices): the whole region; two parts
// (split by the sign of the dominant motion) when one smooth lattice cannot follow the table
// (relative error above 25 %).
std::vector<std::vector<int>> MuscleParts(const GenericHead& g, const Mpa& m) {
  std::vector<std::vector<int>> parts = {std::vector<int>(m.vertices.size())};
  for (size_t k = 0; k < m.vertices.size(); ++k) parts[0][k] = static_cast<int>(k);
  Eigen::MatrixXd dP;
  if (FitMuscle(g, m, parts[0], &dP) > 0.25) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& d : m.displacements) sum += d.cwiseAbs();
    int axis;
    sum.maxCoeff(&axis);
    std::vector<int> pos, neg;
    for (size_t k = 0; k < m.vertices.size(); ++k)
      (m.displacements[k][axis] >= 0 ? pos : neg).push_back(static_cast<int>(k));
    if (!pos.empty() && !neg.empty()) parts = {pos, neg};
  }
  return parts;
}

}  // namespace

std::map<std::string, double> MeasureFapu(const GenericHead& g, const Mesh& head) {
  auto measure = [&](const Mesh& m) {
    const Eigen::Vector3d pl = PointOf(g, m, "pupil_l"), pr = PointOf(g, m, "pupil_r");
    const Eigen::Vector3d sub = PointOf(g, m, "subnasale");
    const Eigen::Vector3d mouth =
        0.5 * (PointOf(g, m, "lip_inner_upper_mid") + PointOf(g, m, "lip_inner_lower_mid"));
    const double es = (pl - pr).norm();
    return std::map<std::string, double>{
        {"ES", es},
        {"IRISD", es},
        {"ENS", 0.5 * (pl.y() + pr.y()) - sub.y()},
        {"MNS", sub.y() - mouth.y()},
        {"MW", (PointOf(g, m, "lip_corner_l") - PointOf(g, m, "lip_corner_r")).norm()}};
  };
  const auto mg = measure(g.mesh), mh = measure(head);
  std::map<std::string, double> out;
  for (const auto& [k, v] : mg) {
    const auto f0 = g.fapu0.find(k + "0");
    const double base = f0 != g.fapu0.end() ? f0->second : v;
    out[k] = v > 1e-9 ? base * mh.at(k) / v : base;
  }
  return out;
}

void MpaRig::CarryMuscles(const GenericHead& g, const Mpa& m, const Mesh& head, double scale,
                          Action* a) {
  const std::vector<std::vector<int>> parts = MuscleParts(g, m);
  a->muscle_of.assign(m.vertices.size(), 0);
  for (size_t p = 0; p < parts.size(); ++p) {
    Eigen::MatrixXd dP;
    FitMuscle(g, m, parts[p], &dP);
    std::vector<int> verts;
    for (int k : parts[p]) verts.push_back(m.vertices[k]), a->muscle_of[k] = static_cast<int>(p);
    MuscleLattice l = RegionLattice(head.V, verts);  // refitted to the region on this head
    l.dP = scale * dP;
    a->muscles.push_back(std::move(l));
  }
  for (size_t k = 0; k < m.vertices.size(); ++k) {
    const MuscleLattice& l = a->muscles[a->muscle_of[k]];
    const auto b = MuscleBasis(l, head.V.row(m.vertices[k]).transpose());
    a->displacements.push_back((b * l.dP).transpose());  // X' - X at intensity 1
  }
}

std::vector<MpaRig::EyeFrame> MpaRig::EyeFrames(const GenericHead& g, const Mesh& head) {
  std::vector<EyeFrame> eyes;
  for (const char* part : {"eye_l", "eye_r"}) {
    const std::vector<int> ball = PartVertices(g.mesh, {part});
    if (ball.size() < 4) continue;
    EyeFrame e;
    e.generic_spread = MeanAndSpread(g.mesh.V, ball, &e.generic_mean);
    const double spread = MeanAndSpread(head.V, ball, &e.head_mean);
    e.scale = e.generic_spread > 0 ? spread / e.generic_spread : 1.0;
    eyes.push_back(e);
  }
  return eyes;
}

MpaRig::Rotation MpaRig::CarryRotation(const GenericHead& g, const MpaRotation& rot,
                                       const Mesh& head, const Eigen::MatrixXd& offset,
                                       const std::vector<EyeFrame>& eyes) {
  Rotation q;
  q.axis = rot.axis.normalized();
  q.angle_radians = rot.angle_degrees * M_PI / 180;
  q.vertices = rot.vertices;
  q.weights = rot.weights;
  // A pivot nearer the eyeball's vertex mean than their RMS spread lies inside the eyeball.
  for (const EyeFrame& e : eyes) {
    if ((rot.pivot - e.generic_mean).norm() >= e.generic_spread) continue;
    q.pivot = e.head_mean + e.scale * (rot.pivot - e.generic_mean);
    return q;
  }
  // The pivot moves with the region: the affine map (least squares) that takes the region's
  // generic vertices to the head's, applied to the generic pivot.
  const int n = static_cast<int>(rot.vertices.size());
  Eigen::MatrixXd A(n, 4), B(n, 3);
  for (int i = 0; i < n; ++i) {
    A.row(i) << g.mesh.V.row(rot.vertices[i]), 1.0;
    B.row(i) = head.V.row(rot.vertices[i]);
  }
  if (n >= 4) {
    const Eigen::MatrixXd X = A.colPivHouseholderQr().solve(B);  // 4 x 3
    q.pivot =
        (Eigen::RowVector4d(rot.pivot.x(), rot.pivot.y(), rot.pivot.z(), 1.0) * X).transpose();
  } else {
    q.pivot = rot.pivot + (n > 0 ? Eigen::Vector3d(offset.row(rot.vertices[0]).transpose())
                                 : Eigen::Vector3d::Zero());
  }
  return q;
}

Status MpaRig::Create(const GenericHead& g, const Mesh& head, MpaRig* rig) {
  if (head.num_vertices() != g.mesh.num_vertices())
    return Status::InvalidArgument(
        "animation: the head has " + std::to_string(head.num_vertices()) +
        " vertices, not the generic head's " + std::to_string(g.mesh.num_vertices()));
  MpaRig r;
  r.neutral_ = head.V;
  const std::map<std::string, double> fapu = MeasureFapu(g, head);
  const Eigen::MatrixXd offset = head.V - g.mesh.V;
  const std::vector<EyeFrame> eyes = EyeFrames(g, head);
  for (const Mpa& m : g.mpas) {
    r.names_.push_back(m.name);
    r.range_.emplace_back(m.min, m.max);
    Action a;
    const std::string unit = FapuOfMpa(g, m.name);
    const double scale = fapu.at(unit) / g.fapu0.at(unit + "0");
    a.vertices = m.vertices;
    if (!m.vertices.empty()) CarryMuscles(g, m, head, scale, &a);
    for (const MpaRotation& rot : m.rotations)
      a.rotations.push_back(CarryRotation(g, rot, head, offset, eyes));
    r.actions_.push_back(std::move(a));
  }
  r.BuildPlayback();
  *rig = std::move(r);
  return Status::Ok();
}

Status MpaRig::FromMorphTargets(const GenericHead& g, const Mesh& head, MpaRig* rig) {
  MpaRig r;
  r.neutral_ = head.V;
  for (const Mpa& m : g.mpas) {
    const auto t =
        std::find_if(head.morph_targets.begin(), head.morph_targets.end(),
                     [&](const headclone::MorphTarget& mt) { return mt.name == m.name; });
    if (t == head.morph_targets.end())
      return Status::InputError("the head has no morph target '" + m.name +
                                "' (heads written by headclone carry one per MPA)");
    r.names_.push_back(m.name);
    r.range_.emplace_back(m.min, m.max);
    Action a;
    for (int v = 0; v < head.num_vertices(); ++v) {
      const Eigen::Vector3d d = t->dV.row(v).transpose();
      if (d.squaredNorm() == 0) continue;
      a.vertices.push_back(v);
      a.displacements.push_back(d);
    }
    r.actions_.push_back(std::move(a));
  }
  r.BuildPlayback();
  *rig = std::move(r);
  return Status::Ok();
}

int MpaRig::FindMpa(const std::string& name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  return it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
}

void MpaRig::BuildPlayback() {
  const int nv = static_cast<int>(neutral_.rows());
  std::vector<int> local(nv, -1);
  touched_.clear();
  auto touch = [&](int v) {
    if (local[v] < 0) local[v] = static_cast<int>(touched_.size()), touched_.push_back(v);
    return local[v];
  };
  disp_local_.assign(actions_.size(), {});
  disp_.assign(actions_.size(), {});
  groups_.clear();
  for (int i = 0; i < static_cast<int>(actions_.size()); ++i) {
    const Action& a = actions_[i];
    for (size_t k = 0; k < a.vertices.size(); ++k) {
      disp_local_[i].push_back(touch(a.vertices[k]));
      disp_[i].push_back(a.displacements[k].cast<float>());
    }
    for (const Rotation& q : a.rotations) {
      Group grp{i, q.pivot, q.axis, q.angle_radians, q.weights, {}, {}};
      std::sort(grp.levels.begin(), grp.levels.end());
      grp.levels.erase(std::unique(grp.levels.begin(), grp.levels.end()), grp.levels.end());
      for (size_t k = 0; k < q.vertices.size(); ++k) {
        grp.local.push_back(touch(q.vertices[k]));
        grp.level.push_back(
            static_cast<int>(std::lower_bound(grp.levels.begin(), grp.levels.end(), q.weights[k]) -
                             grp.levels.begin()));
      }
      groups_.push_back(std::move(grp));
    }
  }
  touched_neutral_.resize(touched_.size(), 3);
  for (size_t t = 0; t < touched_.size(); ++t) touched_neutral_.row(t) = neutral_.row(touched_[t]);
}

void MpaRig::Evaluate(const Eigen::VectorXd& intensities, Eigen::MatrixXd* V) const {
  // Scratch of the calling thread (kept between calls: no allocation per frame), so that
  // threads sharing one rig do not write into each other's buffers.
  thread_local Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> scratch;
  thread_local std::vector<double> weights, cosines, sines;
  if (V->rows() != neutral_.rows() || V->cols() != 3) *V = neutral_;
  const int n = std::min<int>(num_mpas(), static_cast<int>(intensities.size()));
  weights.resize(num_mpas());
  for (int i = 0; i < num_mpas(); ++i)
    weights[i] = i < n ? std::clamp(intensities[i], range_[i].first, range_[i].second) : 0.0;
  scratch = touched_neutral_;
  double* s = scratch.data();
  for (int i = 0; i < num_mpas(); ++i) {
    const float w = static_cast<float>(weights[i]);
    if (w == 0) continue;
    const std::vector<int>& idx = disp_local_[i];
    const std::vector<Eigen::Vector3f>& d = disp_[i];
    for (size_t k = 0; k < idx.size(); ++k) {
      double* p = s + 3 * idx[k];
      p[0] += w * d[k].x(), p[1] += w * d[k].y(), p[2] += w * d[k].z();
    }
  }
  for (const Group& g : groups_) {
    const double a = weights[g.action] * g.angle_radians;
    if (a == 0) continue;
    cosines.resize(g.levels.size());
    sines.resize(g.levels.size());
    for (size_t l = 0; l < g.levels.size(); ++l) {
      cosines[l] = std::cos(a * g.levels[l]);
      sines[l] = std::sin(a * g.levels[l]);
    }
    for (size_t k = 0; k < g.local.size(); ++k) {
      // Rodrigues: p' = c q + s (k x q) + (1 - c)(k . q) k, q = p - pivot.
      double* p = s + 3 * g.local[k];
      const Eigen::Vector3d q = Eigen::Vector3d(p[0], p[1], p[2]) - g.pivot;
      const double c = cosines[g.level[k]], sn = sines[g.level[k]];
      const Eigen::Vector3d r =
          g.pivot + c * q + sn * g.axis.cross(q) + (1 - c) * g.axis.dot(q) * g.axis;
      p[0] = r.x(), p[1] = r.y(), p[2] = r.z();
    }
  }
  double* x = V->col(0).data();
  double* y = V->col(1).data();
  double* z = V->col(2).data();
  for (size_t t = 0; t < touched_.size(); ++t) {
    const int v = touched_[t];
    x[v] = s[3 * t], y[v] = s[3 * t + 1], z[v] = s[3 * t + 2];
  }
}

Eigen::MatrixXd MpaRig::MorphTarget(int i) const {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(num_mpas());
  w[i] = 1;
  Eigen::MatrixXd V;
  Evaluate(w, &V);
  return V - neutral_;
}

std::vector<MorphTarget> MpaRig::MorphTargets() const {
  std::vector<headclone::MorphTarget> out;
  for (int i = 0; i < num_mpas(); ++i) out.push_back({names_[i], MorphTarget(i)});
  return out;
}

MorphAnimation MpaClip(const MpaRig& rig, const Eigen::MatrixXd& weights, double fps,
                       const std::vector<MorphTarget>& targets, const std::string& name) {
  MorphAnimation anim;
  anim.name = name;
  anim.times = Eigen::VectorXd::LinSpaced(weights.rows(), 0, (weights.rows() - 1) / fps);
  anim.weights = Eigen::MatrixXd::Zero(weights.rows(), targets.size());
  for (size_t t = 0; t < targets.size(); ++t)
    if (const int i = rig.FindMpa(targets[t].name); i >= 0) anim.weights.col(t) = weights.col(i);
  return anim;
}

}  // namespace headclone
