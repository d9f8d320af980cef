#include "assembly.h"

#include <cmath>
#include <map>

#include "anthropometry.h"
#include "head_math.h"
#include "parts.h"
#include "surface.h"
#include "textures.h"

namespace headclone::head_builder {
namespace {

// Part indices, in the order of Mesh::parts.
enum { kSkinPart, kHairPart, kEyeL, kEyeR, kTeethUpper, kTeethLower };

// The mesh being assembled, as growing lists.
struct Buffers {
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector2d> UV;
  std::vector<Eigen::Vector3i> F, FUV;
  std::vector<int> face_part;
};

// Texture coordinates of the skin: a front projection between the two feature lines at +-62
// degrees, continued by side projections around the back (docs/generic_head.md, "UV layout").
constexpr double kFeatureLineDeg = 62.0;
constexpr double kUvScaleU = 390.0, kUvScaleV = 340.0;
Eigen::Vector2d SkinUv(const Eigen::Vector3d& p, double theta, bool right_side_of_seam) {
  const double v = (p.y() - kNeckBottomY + 3.0) / kUvScaleV;
  const double t = std::abs(theta);
  if (t <= Deg(kFeatureLineDeg) + 1e-12 && !(right_side_of_seam && t > Deg(170))) {
    return {0.5 + p.x() / kUvScaleU, v};
  }
  const Eigen::Vector2d line = Section(p.y(), Deg(kFeatureLineDeg));  // (x, z) on the feature line
  const double side =
      (theta > 0 || (std::abs(theta - kPi) < 1e-9 && !right_side_of_seam)) ? 1.0 : -1.0;
  return {0.5 + side * (std::abs(line.x()) + (line.y() - p.z())) / kUvScaleU, v};
}

// Skin UVs: one per vertex, plus a second one for the back-midline column (the seam). Returns
// vertex on the back column -> its right-side UV.
std::map<int, int> AddSkinUvs(const Skin& s, Buffers* b) {
  const int nskin = static_cast<int>(b->V.size());
  for (int v = 0; v < nskin; ++v) {
    const double theta = s.col_of[v] < 0 ? 0.0 : s.cols[s.col_of[v]];
    b->UV.push_back(SkinUv(b->V[v], theta, false));
  }
  std::map<int, int> seam_uv;
  const int back_col = s.C - 1;
  for (int r = 0; r < s.R; ++r) {
    const int v = s.Vid(r, back_col);
    seam_uv[v] = static_cast<int>(b->UV.size());
    b->UV.push_back(SkinUv(b->V[v], kPi, true));
  }
  return seam_uv;
}

// The skin's triangles: a fan around the pole, then quads between rows, their diagonal mirrored
// across the midline. Faces whose centroid lies above the hairline are hair.
void AddSkinFaces(const Skin& s, const std::map<int, int>& seam_uv, Buffers* b) {
  auto hair_face = [&](const std::array<int, 3>& f) {
    Eigen::Vector3d c = (b->V[f[0]] + b->V[f[1]] + b->V[f[2]]) / 3.0;
    const double theta = std::atan2(c.x(), c.z()) * 180 / kPi;
    return c.y() > HairlineY(theta);
  };
  auto add_skin_face = [&](int a0, int a1, int a2, bool wrap) {
    auto uv = [&](int v) {
      if (wrap && seam_uv.count(v)) return seam_uv.at(v);
      return v;
    };
    b->F.emplace_back(a0, a1, a2);
    b->FUV.emplace_back(uv(a0), uv(a1), uv(a2));
    b->face_part.push_back(hair_face({a0, a1, a2}) ? kHairPart : kSkinPart);
  };
  for (int c = 0; c < s.C; ++c) {
    const int c1 = (c + 1) % s.C;
    const bool wrap = c1 == 0;
    add_skin_face(s.pole, s.Vid(0, c), s.Vid(0, c1), wrap);
  }
  for (int r = 0; r + 1 < s.R; ++r) {
    for (int c = 0; c < s.C; ++c) {
      const int c1 = (c + 1) % s.C;
      const bool wrap = c1 == 0;
      const int tl = s.VidBelow(r, c), tr = s.VidBelow(r, c1), bl = s.Vid(r + 1, c),
                br = s.Vid(r + 1, c1);
      const bool right_half = s.cols[c] >= 0 && !wrap;  // quad lies at theta >= 0
      if (right_half) {
        add_skin_face(tl, bl, br, wrap);
        add_skin_face(tl, br, tr, wrap);
      } else {
        add_skin_face(tl, bl, tr, wrap);
        add_skin_face(bl, br, tr, wrap);
      }
    }
  }
}

// Appends a separate part's vertices, UVs and faces (indices local to the part); returns the
// index of its first vertex.
int AppendPart(const std::vector<Eigen::Vector3d>& PV, const std::vector<Eigen::Vector2d>& PUV,
               const std::vector<Eigen::Vector3i>& PF, int part, Buffers* b) {
  const int first = static_cast<int>(b->V.size());
  const int uv_first = static_cast<int>(b->UV.size());
  for (auto& p : PV) b->V.push_back(p);
  for (auto& t : PUV) b->UV.push_back(t);
  for (auto& f : PF) {
    b->F.emplace_back(f.array() + first);
    b->FUV.emplace_back(f.array() + uv_first);
    b->face_part.push_back(part);
  }
  return first;
}

void AddEyeballs(Buffers* b, Assembly* a) {
  const std::vector<double> eye_rings = {10, 20, 27.6, 38, 54, 76, 104, 140};
  for (int e = 0; e < 2; ++e) {
    const double sx = e == 0 ? 1.0 : -1.0;
    std::vector<Eigen::Vector3i> EF;
    std::vector<Eigen::Vector2d> EUV;
    std::vector<Eigen::Vector3d> EV;
    AddSphere({sx * kEyeCenterX, kEyeY, kEyeballZ}, kEyeballRadius, eye_rings, 12, &EV, &EUV, &EF);
    const int first = AppendPart(EV, EUV, EF, e == 0 ? kEyeL : kEyeR, b);
    a->eye_first[e] = first;
    a->eye_count[e] = static_cast<int>(EV.size());
    a->eye_front[e] = first;
  }
}

void AddTeeth(Buffers* b, Assembly* a) {
  for (int t = 0; t < 2; ++t) {
    std::vector<Eigen::Vector3i> TF;
    std::vector<Eigen::Vector2d> TUV;
    std::vector<Eigen::Vector3d> TV;
    if (t == 0)
      AddTeethRow(-41.5, -51.6, 91.0, 6.5, true, &TV, &TUV, &TF);
    else
      AddTeethRow(-51.9, -60.0, 89.0, 6.0, false, &TV, &TUV, &TF);
    a->teeth_first[t] = AppendPart(TV, TUV, TF, t == 0 ? kTeethUpper : kTeethLower, b);
    a->teeth_count[t] = static_cast<int>(TV.size());
  }
}

// The lists into the mesh's matrices, with its materials and parts.
void FillMesh(const Buffers& b, Mesh* m) {
  m->V.resize(b.V.size(), 3);
  for (size_t i = 0; i < b.V.size(); ++i) m->V.row(i) = b.V[i].transpose();
  // Exact symmetry: snap midline vertices to x = 0 (they are there up to rounding).
  for (int i = 0; i < m->V.rows(); ++i)
    if (std::abs(m->V(i, 0)) < 1e-9) m->V(i, 0) = 0.0;
  m->F.resize(b.F.size(), 3);
  m->FUV.resize(b.FUV.size(), 3);
  for (size_t i = 0; i < b.F.size(); ++i) {
    m->F.row(i) = b.F[i].transpose();
    m->FUV.row(i) = b.FUV[i].transpose();
  }
  m->UV.resize(b.UV.size(), 2);
  for (size_t i = 0; i < b.UV.size(); ++i) m->UV.row(i) = b.UV[i].transpose();
  m->face_part = Eigen::Map<const Eigen::VectorXi>(b.face_part.data(), b.face_part.size());

  Material skin_mat{"skin", {0.86f, 0.68f, 0.57f}, {}, ""};
  Material hair_mat{"hair", {0.24f, 0.17f, 0.12f}, {}, ""};
  Material eye_mat{"eye", {1, 1, 1}, MakeEyeTexture(), "eye.png"};
  Material teeth_mat{"teeth", {1, 1, 1}, MakeTeethTexture(), "teeth.png"};
  m->materials = {skin_mat, hair_mat, eye_mat, teeth_mat};
  m->parts = {{"skin", 0},  {"hair", 1},        {"eye_l", 2},
              {"eye_r", 2}, {"teeth_upper", 3}, {"teeth_lower", 3}};
}

// Mirror map: grid (row, -theta), slit copies to slit copies, eyes and teeth by position.
std::vector<int> MirrorMap(const Skin& s, int nskin, const Eigen::MatrixXd& V) {
  std::vector<int> mirror(V.rows(), -1);
  for (int v = 0; v < nskin; ++v) {
    if (s.row_of[v] < 0) {
      mirror[v] = v;
      continue;
    }
    const int mc = s.MirrorCol(s.col_of[v]);
    mirror[v] = s.lower_copy[v] ? s.VidBelow(s.row_of[v], mc) : s.Vid(s.row_of[v], mc);
  }
  for (int v = nskin; v < V.rows(); ++v) {
    Eigen::RowVector3d target = V.row(v);
    target.x() = -target.x();
    int best = -1;
    double bd = 1e300;
    for (int u = nskin; u < V.rows(); ++u) {
      const double d = (V.row(u) - target).squaredNorm();
      if (d < bd) bd = d, best = u;
    }
    mirror[v] = best;
  }
  return mirror;
}

}  // namespace

Assembly Assemble() {
  Assembly a;
  a.skin = BuildSkin();
  const Skin& s = a.skin;
  Buffers b;
  b.V = s.V;
  AddSkinFaces(s, AddSkinUvs(s, &b), &b);
  a.skin_vertices = static_cast<int>(s.V.size());
  AddEyeballs(&b, &a);
  AddTeeth(&b, &a);
  FillMesh(b, &a.mesh);
  a.mirror = MirrorMap(s, a.skin_vertices, a.mesh.V);
  return a;
}

}  // namespace headclone::head_builder
