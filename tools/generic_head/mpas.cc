// The generic head's Minimum Perceptible Actions: displacement fields (Gaussian falloffs around
// feature points, on the front of the skin) for the lip corners, cheeks, brows, lips and nose,
// and rotations of the jaw, the lids and the eyeballs about their pivots.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "animation.h"
#include "anthropometry.h"
#include "head_math.h"
#include "lookup.h"

namespace headclone::head_builder {
namespace {

// Builds the MPAs on the assembled head, reading the feature points already in the head.
class MpaBuilder : public HeadLookup {
 public:
  MpaBuilder(const Assembly& a, const GenericHead& h)
      : HeadLookup(a), h_(h), normals_(ComputeVertexNormals(a.mesh.V, a.mesh.F)) {}

  // Lip corners, cheeks and brows, one side at a time (left, then right).
  void AddSideDisplacements(std::vector<Mpa>* out) const {
    for (int sgn : {1, -1}) {
      const std::string sd = sgn > 0 ? "_l" : "_r";
      const Eigen::Vector3d corner = At("lip_corner" + sd);
      out->push_back(Displace("raise_cornerlip" + sd, "lip corner up (smile); negative lowers it",
                              -1, 1, "lip_corner" + sd, [&, corner, sgn](int v) -> Eigen::Vector3d {
                                if (!Front(v)) return Eigen::Vector3d::Zero();
                                const double w = G(P(v), corner, 11, 11, 14);
                                return w * Eigen::Vector3d(1.5 * sgn, 7.0, -1.5);
                              }));
      out->push_back(Displace("stretch_cornerlip" + sd,
                              "lip corner outward (wider mouth); negative narrows", -1, 1,
                              "lip_corner" + sd, [&, corner, sgn](int v) -> Eigen::Vector3d {
                                if (!Front(v)) return Eigen::Vector3d::Zero();
                                const double w = G(P(v), corner, 12, 10, 14);
                                return w * Eigen::Vector3d(7.0 * sgn, 0.5, -3.5);
                              }));
      const Eigen::Vector3d cheek = At("cheek_center" + sd);
      out->push_back(Displace("puff_cheek" + sd, "cheek blown out", 0, 1, "cheek_center" + sd,
                              [&, cheek, sgn](int v) -> Eigen::Vector3d {
                                if (!Front(v) || P(v).x() * sgn < 8) return Eigen::Vector3d::Zero();
                                const double w = G(P(v), cheek, 15, 15, 20);
                                return 8.0 * w * normals_.row(v).transpose();
                              }));
      const Eigen::Vector3d inner = At("brow_inner" + sd), outer = At("brow_outer" + sd);
      out->push_back(Displace("raise_inner_brow" + sd, "inner eyebrow up; negative lowers it", -1,
                              1, "brow_inner" + sd, [&, inner](int v) -> Eigen::Vector3d {
                                if (!Front(v) || P(v).y() < kEyeY + 6)
                                  return Eigen::Vector3d::Zero();
                                const double up =
                                    P(v).y() > inner.y() ? 18.0 : 7.0;  // reaches into the forehead
                                return 6.0 * G(P(v), inner, 10, up, 20) * Eigen::Vector3d(0, 1, 0);
                              }));
      out->push_back(Displace("raise_outer_brow" + sd, "outer eyebrow up; negative lowers it", -1,
                              1, "brow_outer" + sd, [&, outer](int v) -> Eigen::Vector3d {
                                if (!Front(v) || P(v).y() < kEyeY + 6)
                                  return Eigen::Vector3d::Zero();
                                const double up = P(v).y() > outer.y() ? 18.0 : 7.0;
                                return 6.0 * G(P(v), outer, 10, up, 20) * Eigen::Vector3d(0, 1, 0);
                              }));
    }
  }

  // The lips, the frown and the nose wrinkle.
  void AddMidDisplacements(std::vector<Mpa>* out) const {
    const Eigen::Vector3d mouth = At("lip_inner_upper_mid");
    out->push_back(Displace("pucker_lips", "lips pushed forward and rounded", 0, 1, "lip_upper_mid",
                            [&](int v) -> Eigen::Vector3d {
                              if (!Front(v)) return Eigen::Vector3d::Zero();
                              const double w = G(P(v), mouth, 20, 12, 30);
                              return w * Eigen::Vector3d(-0.35 * P(v).x(), 0, 7.0);
                            }));
    out->push_back(Displace("press_lips", "lips pressed together and thinned", 0, 1,
                            "lip_inner_upper_mid", [&](int v) -> Eigen::Vector3d {
                              if (!Front(v)) return Eigen::Vector3d::Zero();
                              const double w = G(P(v), mouth, 22, 6, 30);
                              const double dir = MouthCorner(v) ? 0.0 : UpperFace(v) ? -1.0 : 1.0;
                              return w * Eigen::Vector3d(0, 1.5 * dir, -1.0);
                            }));
    out->push_back(Displace("raise_upper_lip", "upper lip up (sneer); negative lowers it", -1, 1,
                            "lip_inner_upper_mid", [&](int v) -> Eigen::Vector3d {
                              if (!Front(v) || !UpperFace(v) || MouthCorner(v))
                                return Eigen::Vector3d::Zero();
                              return G(P(v), Eigen::Vector3d(0, -46, 100), 20, 7, 30) *
                                     Eigen::Vector3d(0, 4.5, 0.5);
                            }));
    out->push_back(Displace("lower_lower_lip", "lower lip down; negative raises it", -1, 1,
                            "lip_inner_lower_mid", [&](int v) -> Eigen::Vector3d {
                              if (!Front(v) || !LowerFace(v) || MouthCorner(v))
                                return Eigen::Vector3d::Zero();
                              return G(P(v), Eigen::Vector3d(0, -57, 100), 20, 7, 30) *
                                     Eigen::Vector3d(0, -4.5, 0.5);
                            }));
    out->push_back(Displace("squeeze_brows", "inner brows pulled together and down (frown)", 0, 1,
                            "brow_inner_l", [&](int v) -> Eigen::Vector3d {
                              if (!Front(v) || P(v).y() < kEyeY + 6) return Eigen::Vector3d::Zero();
                              const double wl = G(P(v), At("brow_inner_l"), 9, 9, 20);
                              const double wr = G(P(v), At("brow_inner_r"), 9, 9, 20);
                              return wl * Eigen::Vector3d(-4, -1.5, 0.5) +
                                     wr * Eigen::Vector3d(4, -1.5, 0.5);
                            }));
    out->push_back(Displace("wrinkle_nose", "nose wrinkled: alae and nose sides up", 0, 1,
                            "nose_wing_l", [&](int v) -> Eigen::Vector3d {
                              if (!Front(v)) return Eigen::Vector3d::Zero();
                              const double w = G(P(v), Eigen::Vector3d(12, -18, 100), 8, 9, 30) +
                                               G(P(v), Eigen::Vector3d(-12, -18, 100), 8, 9, 30);
                              return std::min(w, 1.0) * Eigen::Vector3d(0, 2.5, -0.5);
                            }));
  }

  // The jaw turns about the temporomandibular axis: the skin below the mouth line (the corners
  // half), fading above it, toward the ears and down the neck, and the lower teeth.
  void AddJaw(std::vector<Mpa>* out) const {
    const Assembly& a = assembly();
    const Skin& s = skin();
    Mpa m;
    m.name = "open_jaw";
    m.description = "jaw rotates down about the temporomandibular axis";
    m.min = 0;
    m.max = 1;
    m.kind = "rotate";
    m.driver = "chin_bottom";
    MpaRotation r;
    r.pivot = {0, -8, 8};
    r.axis = {1, 0, 0};
    r.angle_degrees = 18;
    for (int v = 0; v < a.skin_vertices; ++v) {
      const Eigen::Vector3d p = P(v);
      if (p.z() < -5 || s.row_of[v] < 0) continue;
      double wy;
      if (MouthCorner(v))
        wy = 0.5;
      else if (LowerFace(v))
        wy = 1.0;
      else
        wy = Smoothstep(kStomionY + 1, kStomionY - 8, p.y());
      const double theta = std::abs(Theta(v)) * 180 / kPi;
      const double w = wy * Smoothstep(85, 45, theta) * Smoothstep(-135, -108, p.y()) *
                       Smoothstep(-5, 25, p.z());
      if (w < 0.01) continue;
      r.vertices.push_back(v);
      r.weights.push_back(w);
    }
    for (int v = a.teeth_first[1]; v < a.teeth_first[1] + a.teeth_count[1]; ++v) {
      r.vertices.push_back(v);
      r.weights.push_back(1.0);
    }
    m.rotations.push_back(r);
    out->push_back(m);
  }

  // Each lid turns about the lid sphere's centre: the slit row with a falloff over the rows above
  // (upper lid) or below (lower lid), weaker toward the corners.
  void AddLids(std::vector<Mpa>* out) const {
    const Skin& s = skin();
    for (int e = 0; e < 2; ++e) {
      const double sx = e == 0 ? 1.0 : -1.0;
      const std::string sd = e == 0 ? "_l" : "_r";
      const int a = e == 0 ? s.eye_cols_l[0] : s.MirrorCol(s.eye_cols_l[1]);
      const int b = e == 0 ? s.eye_cols_l[1] : s.MirrorCol(s.eye_cols_l[0]);
      const double inner = std::abs(P(s.Vid(s.eye_row, e == 0 ? a : b)).x());
      const double outer = std::abs(P(s.Vid(s.eye_row, e == 0 ? b : a)).x());
      for (int lid = 0; lid < 2; ++lid) {
        Mpa m;
        m.name = std::string(lid == 0 ? "close_upper_lid" : "close_lower_lid") + sd;
        m.description =
            lid == 0 ? "upper eyelid down over the eye (1 = closed)" : "lower eyelid up";
        m.min = 0;
        m.max = 1;
        m.kind = "rotate";
        m.driver = (lid == 0 ? "upper_lid_center" : "lower_lid_center") + sd;
        MpaRotation r;
        r.pivot = {sx * kEyeCenterX, kEyeY, kLidCenterZ};
        r.axis = {1, 0, 0};
        r.angle_degrees = lid == 0 ? 22.0 : -6.0;
        const std::vector<double> rows_w = lid == 0
                                               ? std::vector<double>{1.0, 0.75, 0.45, 0.2, 0.05}
                                               : std::vector<double>{1.0, 0.6, 0.3, 0.1};
        for (int c = a + 1; c < b; ++c) {
          const double u = (std::abs(P(s.Vid(s.eye_row, c)).x()) - inner) / (outer - inner);
          const double wc = std::pow(std::max(0.0, std::sin(kPi * u)), 0.35);
          for (size_t k = 0; k < rows_w.size(); ++k) {
            const int v = lid == 0 ? s.Vid(s.eye_row - static_cast<int>(k), c)
                                   : (k == 0 ? s.VidBelow(s.eye_row, c)
                                             : s.Vid(s.eye_row + static_cast<int>(k), c));
            r.vertices.push_back(v);
            r.weights.push_back(wc * rows_w[k]);
          }
        }
        m.rotations.push_back(r);
        out->push_back(m);
      }
    }
  }

  // Both eyeballs turn together about their centres.
  void AddLooks(std::vector<Mpa>* out) const {
    const Assembly& a = assembly();
    struct Look {
      const char* name;
      const char* desc;
      Eigen::Vector3d axis;
      double angle;
    };
    const Look looks[] = {{"look_left", "both eyes turn to the subject's left", {0, 1, 0}, 30},
                          {"look_right", "both eyes turn to the subject's right", {0, 1, 0}, -30},
                          {"look_up", "both eyes turn up", {1, 0, 0}, -22},
                          {"look_down", "both eyes turn down", {1, 0, 0}, 22}};
    for (const auto& l : looks) {
      Mpa m;
      m.name = l.name;
      m.description = l.desc;
      m.min = 0;
      m.max = 1;
      m.kind = "rotate";
      m.driver = "pupil_l";
      for (int e = 0; e < 2; ++e) {
        MpaRotation r;
        r.pivot = {(e == 0 ? 1.0 : -1.0) * kEyeCenterX, kEyeY, kEyeballZ};
        r.axis = l.axis;
        r.angle_degrees = l.angle;
        for (int v = a.eye_first[e]; v < a.eye_first[e] + a.eye_count[e]; ++v) {
          r.vertices.push_back(v);
          r.weights.push_back(1.0);
        }
        m.rotations.push_back(r);
      }
      out->push_back(m);
    }
  }

 private:
  bool Front(int v) const { return P(v).z() > 30.0; }
  // A displacement MPA: field(v) for every skin vertex, those under 0.02 mm left out.
  Mpa Displace(const std::string& name, const std::string& description, double lo, double hi,
               const std::string& driver, const std::function<Eigen::Vector3d(int)>& field) const {
    Mpa m;
    m.name = name;
    m.description = description;
    m.min = lo;
    m.max = hi;
    m.kind = "displace";
    m.driver = driver;
    for (int v = 0; v < assembly().skin_vertices; ++v) {
      const Eigen::Vector3d d = field(v);
      if (d.norm() < 0.02) continue;
      m.vertices.push_back(v);
      m.displacements.push_back(d);
    }
    return m;
  }
  static double G(const Eigen::Vector3d& p, const Eigen::Vector3d& c, double sx, double sy,
                  double sz) {
    const Eigen::Vector3d d = (p - c).cwiseQuotient(Eigen::Vector3d(sx, sy, sz));
    return std::exp(-0.5 * d.squaredNorm());
  }
  Eigen::Vector3d At(const std::string& name) const { return h_.PointPosition(h_.FindPoint(name)); }

  const GenericHead& h_;
  const Eigen::MatrixXd normals_;  // of the assembled mesh
};

}  // namespace

void BuildMpas(const Assembly& a, GenericHead* head) {
  const MpaBuilder b(a, *head);
  std::vector<Mpa>* out = &head->mpas;
  b.AddSideDisplacements(out);
  b.AddMidDisplacements(out);
  b.AddJaw(out);
  b.AddLids(out);
  b.AddLooks(out);
}

}  // namespace headclone::head_builder
