#include "animation/animation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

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

Eigen::Vector3d AxisDirection(const std::string& axis) {
  const double s = axis[0] == '-' ? -1 : 1;
  const char c = axis.back();
  return s * (c == 'x'   ? Eigen::Vector3d::UnitX()
              : c == 'y' ? Eigen::Vector3d::UnitY()
                         : Eigen::Vector3d::UnitZ());
}

constexpr int kN = MuscleLattice::kDegree;
constexpr int kControlPoints = (kN + 1) * (kN + 1) * (kN + 1);

double Bernstein(int i, double t) {
  static const double kBinom[] = {1, 3, 3, 1};
  return kBinom[i] * std::pow(1 - t, kN - i) * std::pow(t, i);
}

// Tensor-product Bernstein basis at local coordinates stu, control point (i, j, k) at
// (i * (n+1) + j) * (n+1) + k.
Eigen::Matrix<double, 1, kControlPoints> Basis(const Eigen::Vector3d& stu) {
  double bx[kN + 1], by[kN + 1], bz[kN + 1];  // the 1D factors, 3 (n+1) instead of 3 (n+1)^3
  for (int i = 0; i <= kN; ++i)
    bx[i] = Bernstein(i, stu.x()), by[i] = Bernstein(i, stu.y()), bz[i] = Bernstein(i, stu.z());
  Eigen::Matrix<double, 1, kControlPoints> b;
  for (int i = 0; i <= kN; ++i)
    for (int j = 0; j <= kN; ++j)
      for (int k = 0; k <= kN; ++k) b[(i * (kN + 1) + j) * (kN + 1) + k] = bx[i] * by[j] * bz[k];
  return b;
}

Eigen::Vector3d Local(const MuscleLattice& l, const Eigen::Vector3d& X) {
  return (X - l.origin).cwiseQuotient(l.size);
}

Eigen::Vector3d ControlPoint(const MuscleLattice& l, int index) {
  const int i = index / ((kN + 1) * (kN + 1)), j = (index / (kN + 1)) % (kN + 1),
            k = index % (kN + 1);
  return l.origin + Eigen::Vector3d(i, j, k).cwiseProduct(l.size) / kN;
}

// The region's box on a mesh, padded by 5 % (at least 1 mm) so that no vertex sits on a face.
MuscleLattice RegionBox(const Eigen::MatrixXd& V, const std::vector<int>& region) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int v : region) {
    lo = lo.cwiseMin(V.row(v).transpose());
    hi = hi.cwiseMax(V.row(v).transpose());
  }
  const Eigen::Vector3d pad = (0.05 * (hi - lo)).cwiseMax(1.0);
  MuscleLattice l;
  l.origin = lo - pad;
  l.size = hi - lo + 2 * pad;
  l.dP = Eigen::MatrixXd::Zero(kControlPoints, 3);
  return l;
}

// Control-point displacements whose FFD reproduces `D` on the region of the generic head (ridge
// least squares: the control points a region does not reach stay put).
Eigen::MatrixXd FitControlPoints(const MuscleLattice& l, const Eigen::MatrixXd& V,
                                 const std::vector<int>& region,
                                 const std::vector<Eigen::Vector3d>& D) {
  Eigen::MatrixXd B(region.size(), kControlPoints), R(region.size(), 3);
  for (size_t r = 0; r < region.size(); ++r) {
    B.row(r) = Basis(Local(l, V.row(region[r]).transpose()));
    R.row(r) = D[r].transpose();
  }
  Eigen::MatrixXd A = B.transpose() * B;
  const double lambda = 1e-6 * A.trace() / kControlPoints;
  A.diagonal().array() += lambda;
  return A.ldlt().solve(B.transpose() * R);
}

}  // namespace

Eigen::Vector3d MuscleFfd(const MuscleLattice& l, const Eigen::Vector3d& X, double I) {
  const auto b = Basis(Local(l, X));
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int q = 0; q < kControlPoints; ++q)
    out += b[q] * (ControlPoint(l, q) + I * l.dP.row(q).transpose());
  return out;
}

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

Status MpaRig::Create(const GenericHead& g, const Mesh& head, MpaRig* rig) {
  if (head.num_vertices() != g.mesh.num_vertices())
    return Status::InvalidArgument(
        "animation: the head has " + std::to_string(head.num_vertices()) +
        " vertices, not the generic head's " + std::to_string(g.mesh.num_vertices()));
  MpaRig r;
  r.neutral_ = head.V;
  const std::map<std::string, double> fapu = MeasureFapu(g, head);
  const Eigen::MatrixXd offset = head.V - g.mesh.V;
  for (const Mpa& m : g.mpas) {
    r.names_.push_back(m.name);
    r.range_.emplace_back(m.min, m.max);
    Action a;
    const std::string unit = FapuOfMpa(g, m.name);
    const double scale = fapu.at(unit) / g.fapu0.at(unit + "0");
    a.vertices = m.vertices;
    if (!m.vertices.empty()) {
      // One muscle over the region; two (split by the sign of the dominant motion) when one
      // smooth lattice cannot follow the table (relative error above 25 %).
      std::vector<std::vector<int>> parts = {std::vector<int>(m.vertices.size())};
      for (size_t k = 0; k < m.vertices.size(); ++k) parts[0][k] = static_cast<int>(k);
      auto fit_error = [&](const std::vector<int>& part, Eigen::MatrixXd* dP) {
        std::vector<int> verts;
        std::vector<Eigen::Vector3d> D;
        for (int k : part) verts.push_back(m.vertices[k]), D.push_back(m.displacements[k]);
        const MuscleLattice box = RegionBox(g.mesh.V, verts);
        *dP = FitControlPoints(box, g.mesh.V, verts, D);
        double err = 0, norm = 0;
        for (size_t r = 0; r < verts.size(); ++r) {
          const Eigen::Vector3d got =
              (Basis(Local(box, g.mesh.V.row(verts[r]).transpose())) * *dP).transpose();
          err += (got - D[r]).squaredNorm();
          norm += D[r].squaredNorm();
        }
        return norm > 0 ? std::sqrt(err / norm) : 0.0;
      };
      Eigen::MatrixXd dP;
      if (fit_error(parts[0], &dP) > 0.25) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const auto& d : m.displacements) sum += d.cwiseAbs();
        int axis;
        sum.maxCoeff(&axis);
        std::vector<int> pos, neg;
        for (size_t k = 0; k < m.vertices.size(); ++k)
          (m.displacements[k][axis] >= 0 ? pos : neg).push_back(static_cast<int>(k));
        if (!pos.empty() && !neg.empty()) parts = {pos, neg};
      }
      a.muscle_of.assign(m.vertices.size(), 0);
      for (size_t p = 0; p < parts.size(); ++p) {
        fit_error(parts[p], &dP);
        std::vector<int> verts;
        for (int k : parts[p]) verts.push_back(m.vertices[k]), a.muscle_of[k] = static_cast<int>(p);
        MuscleLattice l = RegionBox(head.V, verts);  // refitted to the region on this head
        l.dP = scale * dP;
        a.muscles.push_back(std::move(l));
      }
      for (size_t k = 0; k < m.vertices.size(); ++k) {
        const MuscleLattice& l = a.muscles[a.muscle_of[k]];
        const auto b = Basis(Local(l, head.V.row(m.vertices[k]).transpose()));
        a.displacements.push_back((b * l.dP).transpose());  // X' - X at intensity 1
      }
    }
    for (const MpaRotation& rot : m.rotations) {
      Rotation q;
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
      q.axis = rot.axis.normalized();
      q.angle_radians = rot.angle_degrees * M_PI / 180;
      q.vertices = rot.vertices;
      q.weights = rot.weights;
      a.rotations.push_back(std::move(q));
    }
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

// ---------------------------------------------------------------------------------------------
// FAP streams

Status ParseFapStream(const std::string& text, const std::string& what, FapStream* out) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& msg) {
    return Status::InputError(what + ":" + std::to_string(line_no) + ": " + msg);
  };
  auto next_line = [&](std::string* l) {
    while (std::getline(in, *l)) {
      ++line_no;
      if (l->find_first_not_of(" \t\r") != std::string::npos &&
          (*l)[l->find_first_not_of(" \t")] != '#')
        return true;
    }
    return false;
  };
  FapStream s;
  if (!next_line(&line)) return fail("empty: no header line \"2.1 NAME FPS FRAMES\"");
  {
    std::istringstream h(line);
    std::vector<std::string> tok;
    for (std::string t; h >> t;) tok.push_back(t);
    if (tok.size() < 4) return fail("header needs version, name, frame rate and frame count");
    char* end = nullptr;
    const std::string& rate = tok[tok.size() - 2];
    s.fps = std::strtod(rate.c_str(), &end);
    // A plain decimal (strtod also takes "inf", "nan" and hexadecimal floats).
    if (*end != 0 || rate.find_first_not_of("0123456789.+-eE") != std::string::npos ||
        !(s.fps > 0 && s.fps <= 1000))
      return fail("frame rate '" + rate + "' is not a number in 0..1000");
    const long frames = std::strtol(tok.back().c_str(), &end, 10);
    if (*end != 0 || frames < 1 || frames > 1000000)
      return fail("frame count is not a positive integer");
    // Each frame takes a mask line of 68 bits (a character each at the least): a header may not
    // promise more frames than the text can hold (the frames are allocated before they are read).
    if (static_cast<double>(frames) * 68 > static_cast<double>(text.size()))
      return fail("the header promises " + std::to_string(frames) + " frames; the file is too " +
                  "short to hold them");
    s.name = tok[1];
    for (size_t i = 2; i + 2 < tok.size(); ++i) s.name += " " + tok[i];  // names with spaces
    s.values = Eigen::MatrixXd::Constant(frames, 69, std::numeric_limits<double>::quiet_NaN());
    s.expression.assign(frames, {-1, -1, -1, -1});
  }
  for (int f = 0; f < s.num_frames(); ++f) {
    if (!next_line(&line))
      return fail("the header promises " + std::to_string(s.num_frames()) + " frames, found " +
                  std::to_string(f));
    std::istringstream m(line);
    std::vector<int> mask;
    for (int b; m >> b;) {
      if (b != 0 && b != 1) return fail("mask values must be 0 or 1");
      mask.push_back(b);
    }
    if (!m.eof()) return fail("mask line has a non-number");
    if (mask.size() != 68)
      return fail("mask line has " + std::to_string(mask.size()) + " bits, not 68");
    if (!next_line(&line)) return fail("frame " + std::to_string(f) + " has a mask but no values");
    std::istringstream v(line);
    std::vector<double> vals;
    for (double x; v >> x;) vals.push_back(x);
    if (!v.eof()) return fail("value line has a non-number");
    size_t need = 1;
    for (int i = 0; i < 68; ++i) need += mask[i] ? (i == 0 ? 4 : i == 1 ? 6 : 1) : 0;
    if (vals.size() != need)
      return fail("value line has " + std::to_string(vals.size()) + " numbers; the mask asks for " +
                  std::to_string(need) + " (frame number first)");
    size_t k = 1;
    for (int i = 0; i < 68; ++i) {
      if (!mask[i]) continue;
      const int fap = i + 1;
      if (fap == 1) {
        k += 4;  // viseme: select1, select2, blend, def (visemes come from scripts)
      } else if (fap == 2) {
        // expression_select1, intensity1, select2, intensity2 (ISO 14496-2: selects 0..6,
        // intensities 0..63); anything else is refused before it is made an int.
        for (int e = 0; e < 4; ++e) {
          const double v = vals[k + e], top = e % 2 == 0 ? 6 : 63;
          if (!(v >= 0 && v <= top))
            return fail("expression value " + std::to_string(v) + " is outside 0.." +
                        std::to_string(static_cast<int>(top)));
        }
        s.expression[f] = {static_cast<int>(vals[k]), static_cast<int>(vals[k + 1]),
                           static_cast<int>(vals[k + 2]), static_cast<int>(vals[k + 3])};
        k += 6;
      } else {
        s.values(f, fap) = vals[k++];
      }
    }
  }
  *out = std::move(s);
  return Status::Ok();
}

Status ReadFapStream(const std::string& path, FapStream* stream) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InputError(path + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseFapStream(ss.str(), path, stream);
}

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

// ---------------------------------------------------------------------------------------------
// Expressions, visemes, scripts

const std::vector<NamedPose>& Expressions() {
  static const std::vector<NamedPose> kPoses = {
      {"neutral", {}},
      {"joy",
       {{"raise_cornerlip_l", 0.9},
        {"raise_cornerlip_r", 0.9},
        {"stretch_cornerlip_l", 0.5},
        {"stretch_cornerlip_r", 0.5},
        {"puff_cheek_l", 0.3},
        {"puff_cheek_r", 0.3},
        {"close_lower_lid_l", 0.3},
        {"close_lower_lid_r", 0.3},
        {"open_jaw", 0.1}}},
      {"sadness",
       {{"raise_inner_brow_l", 0.8},
        {"raise_inner_brow_r", 0.8},
        {"raise_outer_brow_l", -0.3},
        {"raise_outer_brow_r", -0.3},
        {"raise_cornerlip_l", -0.6},
        {"raise_cornerlip_r", -0.6},
        {"close_upper_lid_l", 0.35},
        {"close_upper_lid_r", 0.35},
        {"look_down", 0.3}}},
      {"anger",
       {{"squeeze_brows", 0.9},
        {"raise_inner_brow_l", -0.6},
        {"raise_inner_brow_r", -0.6},
        {"press_lips", 0.7},
        {"wrinkle_nose", 0.3},
        {"close_lower_lid_l", 0.3},
        {"close_lower_lid_r", 0.3},
        {"stretch_cornerlip_l", -0.2},
        {"stretch_cornerlip_r", -0.2}}},
      {"fear",
       {{"raise_inner_brow_l", 0.9},
        {"raise_inner_brow_r", 0.9},
        {"raise_outer_brow_l", 0.5},
        {"raise_outer_brow_r", 0.5},
        {"squeeze_brows", 0.4},
        {"stretch_cornerlip_l", 0.6},
        {"stretch_cornerlip_r", 0.6},
        {"open_jaw", 0.3},
        {"lower_lower_lip", 0.4}}},
      {"disgust",
       {{"wrinkle_nose", 0.9},
        {"raise_upper_lip", 0.7},
        {"raise_cornerlip_l", -0.3},
        {"raise_cornerlip_r", -0.3},
        {"squeeze_brows", 0.4},
        {"close_lower_lid_l", 0.4},
        {"close_lower_lid_r", 0.4}}},
      {"surprise",
       {{"raise_inner_brow_l", 1.0},
        {"raise_inner_brow_r", 1.0},
        {"raise_outer_brow_l", 1.0},
        {"raise_outer_brow_r", 1.0},
        {"open_jaw", 0.6},
        {"lower_lower_lip", 0.3}}},
  };
  return kPoses;
}

const std::vector<NamedPose>& Visemes() {
  static const std::vector<NamedPose> kPoses = {
      {"viseme_none", {}},
      {"viseme_pbm", {{"press_lips", 0.9}}},
      {"viseme_fv", {{"lower_lower_lip", -0.5}, {"raise_upper_lip", 0.3}, {"open_jaw", 0.05}}},
      {"viseme_th",
       {{"open_jaw", 0.2}, {"stretch_cornerlip_l", 0.2}, {"stretch_cornerlip_r", 0.2}}},
      {"viseme_td",
       {{"open_jaw", 0.15}, {"stretch_cornerlip_l", 0.2}, {"stretch_cornerlip_r", 0.2}}},
      {"viseme_kg", {{"open_jaw", 0.25}}},
      {"viseme_chjsh", {{"pucker_lips", 0.5}, {"open_jaw", 0.15}}},
      {"viseme_sz",
       {{"open_jaw", 0.08}, {"stretch_cornerlip_l", 0.35}, {"stretch_cornerlip_r", 0.35}}},
      {"viseme_nl", {{"open_jaw", 0.2}}},
      {"viseme_r", {{"pucker_lips", 0.4}, {"open_jaw", 0.15}}},
      {"viseme_aa", {{"open_jaw", 0.7}, {"lower_lower_lip", 0.3}}},
      {"viseme_e", {{"open_jaw", 0.4}, {"stretch_cornerlip_l", 0.4}, {"stretch_cornerlip_r", 0.4}}},
      {"viseme_i", {{"open_jaw", 0.2}, {"stretch_cornerlip_l", 0.6}, {"stretch_cornerlip_r", 0.6}}},
      {"viseme_o", {{"open_jaw", 0.5}, {"pucker_lips", 0.7}}},
      {"viseme_u", {{"pucker_lips", 0.9}, {"open_jaw", 0.2}}},
  };
  return kPoses;
}

bool PoseIntensities(const GenericHead& g, const std::string& name, Eigen::VectorXd* out) {
  for (const auto* table : {&Expressions(), &Visemes()}) {
    for (const NamedPose& p : *table) {
      if (p.name != name) continue;
      *out = Eigen::VectorXd::Zero(g.mpas.size());
      for (const auto& [mpa, w] : p.intensities) {
        for (size_t i = 0; i < g.mpas.size(); ++i)
          if (g.mpas[i].name == mpa) (*out)[i] += w;
      }
      return true;
    }
  }
  return false;
}

namespace {
double Ease(const std::string& e, double x) {
  x = std::clamp(x, 0.0, 1.0);
  if (e == "linear") return x;
  if (e == "ease-in") return x * x;
  if (e == "ease-out") return 1 - (1 - x) * (1 - x);
  return x * x * (3 - 2 * x);  // ease-in-out
}
}  // namespace

void AnimationScript::Evaluate(double t, Eigen::VectorXd* w) const {
  if (keys.empty()) return;
  *w = Eigen::VectorXd::Zero(keys[0].pose.size());
  for (const ScriptKey& k : keys) {
    const double end = k.start + k.duration;
    if (t < k.start || t > end) continue;
    const double ramp = std::min(0.3, k.duration / 3);
    const double x = std::min((t - k.start) / ramp, (end - t) / ramp);
    *w += k.intensity * Ease(k.easing, x) * k.pose;
  }
}

Status ParseAnimationScript(const GenericHead& g, const std::string& text, const std::string& what,
                            AnimationScript* out) {
  AnimationScript s;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (const size_t c = line.find('#'); c != std::string::npos) line.resize(c);
    std::istringstream l(line);
    std::vector<std::string> tok;
    for (std::string t; l >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    auto fail = [&](const std::string& msg) {
      return Status::InputError(what + ":" + std::to_string(line_no) + ": " + msg);
    };
    if (tok.size() < 4 || tok.size() > 5)
      return fail("expected START DURATION TARGET INTENSITY [EASING]");
    ScriptKey k;
    char* end = nullptr;
    k.start = std::strtod(tok[0].c_str(), &end);
    if (*end != 0 || !(k.start >= 0 && k.start < 1e6))
      return fail("START is not a time in seconds");
    k.duration = std::strtod(tok[1].c_str(), &end);
    if (*end != 0 || !(k.duration > 0 && k.duration < 1e6)) return fail("DURATION must be > 0 s");
    k.target = tok[2];
    k.intensity = std::strtod(tok[3].c_str(), &end);
    if (*end != 0 || !std::isfinite(k.intensity)) return fail("INTENSITY is not a number");
    if (tok.size() == 5) k.easing = tok[4];
    if (k.easing != "linear" && k.easing != "ease-in" && k.easing != "ease-out" &&
        k.easing != "ease-in-out")
      return fail("EASING must be linear, ease-in, ease-out or ease-in-out");
    if (!PoseIntensities(g, k.target, &k.pose)) {
      k.pose = Eigen::VectorXd::Zero(g.mpas.size());
      bool found = false;
      for (size_t i = 0; i < g.mpas.size(); ++i)
        if (g.mpas[i].name == k.target) k.pose[i] = 1, found = true;
      if (!found) return fail("'" + k.target + "' is not an expression, viseme or MPA");
    }
    s.length = std::max(s.length, k.start + k.duration);
    s.keys.push_back(std::move(k));
  }
  if (s.keys.empty()) return Status::InputError(what + ": no keys");
  *out = std::move(s);
  return Status::Ok();
}

Status ReadAnimationScript(const GenericHead& g, const std::string& path, AnimationScript* script) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InputError(path + ": cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseAnimationScript(g, ss.str(), path, script);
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

Eigen::MatrixXd SampleScript(const AnimationScript& script, double fps, int num_mpas) {
  const int frames = std::max(1, static_cast<int>(std::ceil(script.length * fps)) + 1);
  Eigen::MatrixXd out(frames, num_mpas);
  Eigen::VectorXd w;
  for (int f = 0; f < frames; ++f) {
    script.Evaluate(f / fps, &w);
    out.row(f) = w.transpose();
  }
  return out;
}

}  // namespace headclone
