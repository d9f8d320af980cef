#include "core/mesh.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <limits>

namespace headclone {

bool Mesh::has_texture() const {
  for (const auto& m : materials)
    if (!m.texture.empty()) return true;
  return false;
}

int Mesh::FindPart(const std::string& name) const {
  for (size_t i = 0; i < parts.size(); ++i)
    if (parts[i].name == name) return static_cast<int>(i);
  return -1;
}

int Mesh::PartFaceCount(int p) const { return static_cast<int>((face_part.array() == p).count()); }

BoundingBox ComputeBoundingBox(const Eigen::MatrixXd& V) {
  BoundingBox box;
  box.min.setConstant(std::numeric_limits<double>::infinity());
  box.max.setConstant(-std::numeric_limits<double>::infinity());
  if (V.rows() > 0) {
    box.min = V.colwise().minCoeff().transpose();
    box.max = V.colwise().maxCoeff().transpose();
  }
  return box;
}

Eigen::MatrixXd ComputeVertexNormals(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(V.rows(), 3);
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);  // length = 2 * area: area weighting
    for (int k = 0; k < 3; ++k) N.row(F(f, k)) += n.transpose();
  }
  for (int v = 0; v < N.rows(); ++v) {
    const double len = N.row(v).norm();
    if (len > 0)
      N.row(v) /= len;
    else
      N.row(v) << 0, 0, 1;
  }
  return N;
}

Status ValidateMesh(const Mesh& m, const std::string& what) {
  auto err = [&](const std::string& msg) { return Status::InputError(what + ": " + msg); };
  if (m.V.cols() != 3 && m.V.rows() > 0) return err("vertex array must be #V by 3");
  if (!m.V.allFinite()) {
    for (int v = 0; v < m.V.rows(); ++v)
      if (!m.V.row(v).allFinite())
        return err("vertex " + std::to_string(v) + " is NaN or infinite");
  }
  if (m.F.rows() > 0) {
    if (m.F.cols() != 3) return err("face array must be #F by 3");
    if (m.F.minCoeff() < 0 || m.F.maxCoeff() >= m.V.rows()) {
      return err("face index out of range (" + std::to_string(m.V.rows()) + " vertices)");
    }
  }
  if (m.FUV.rows() > 0) {
    if (m.FUV.rows() != m.F.rows() || m.FUV.cols() != 3) {
      return err("texture index list does not match the face list");
    }
    if (m.FUV.minCoeff() < 0 || m.FUV.maxCoeff() >= m.UV.rows()) {
      return err("texture coordinate index out of range (" + std::to_string(m.UV.rows()) +
                 " texture coordinates)");
    }
    if (!m.UV.allFinite()) return err("texture coordinates contain NaN or infinite values");
  }
  if (m.N.rows() > 0 && (m.N.rows() != m.V.rows() || !m.N.allFinite())) {
    return err("normals do not match the vertices");
  }
  if (m.C.rows() > 0 && m.C.rows() != m.V.rows()) return err("colours do not match the vertices");
  if (m.face_part.size() != m.F.rows()) return err("every face needs a part");
  for (int f = 0; f < m.face_part.size(); ++f) {
    if (m.face_part[f] < 0 || m.face_part[f] >= static_cast<int>(m.parts.size())) {
      return err("face " + std::to_string(f) + " has no valid part");
    }
  }
  for (const auto& p : m.parts) {
    if (p.material >= static_cast<int>(m.materials.size())) {
      return err("part '" + p.name + "' refers to a missing material");
    }
  }
  for (const auto& t : m.morph_targets) {
    if (t.dV.rows() != m.V.rows() || t.dV.cols() != 3 || !t.dV.allFinite()) {
      return err("morph target '" + t.name + "' does not match the vertices");
    }
  }
  for (const auto& a : m.animations) {
    if (a.weights.rows() != a.times.size() ||
        a.weights.cols() != static_cast<int>(m.morph_targets.size())) {
      return err("animation '" + a.name + "' does not match the morph targets");
    }
    for (int k = 1; k < a.times.size(); ++k) {
      if (!(a.times[k] > a.times[k - 1]))
        return err("animation '" + a.name + "' times must increase");
    }
  }
  return Status::Ok();
}

double MeanAndSpread(const Eigen::MatrixXd& V, const std::vector<int>& rows,
                     Eigen::Vector3d* mean) {
  *mean = Eigen::Vector3d::Zero();
  if (rows.empty()) return 0;
  for (int v : rows) *mean += V.row(v).transpose();
  *mean /= rows.size();
  double ss = 0;
  for (int v : rows) ss += (V.row(v).transpose() - *mean).squaredNorm();
  return std::sqrt(ss / rows.size());
}

std::vector<int> PartVertices(const Mesh& mesh, const std::vector<std::string>& part_names) {
  std::vector<char> wanted(mesh.parts.size(), 0);
  for (const auto& n : part_names) {
    const int p = mesh.FindPart(n);
    if (p >= 0) wanted[p] = 1;
  }
  std::vector<char> used(mesh.V.rows(), 0);
  for (int f = 0; f < mesh.F.rows(); ++f)
    if (wanted[mesh.face_part[f]])
      for (int k = 0; k < 3; ++k) used[mesh.F(f, k)] = 1;
  std::vector<int> out;
  for (int v = 0; v < static_cast<int>(used.size()); ++v)
    if (used[v]) out.push_back(v);
  return out;
}

void MergeParts(Mesh* mesh) {
  int material = -1;
  for (const auto& p : mesh->parts) {
    if (p.material < 0) continue;
    if (material < 0 || (mesh->materials[material].texture.empty() &&
                         !mesh->materials[p.material].texture.empty())) {
      material = p.material;
    }
  }
  mesh->parts = {{"merged", material}};
  mesh->face_part = Eigen::VectorXi::Zero(mesh->F.rows());
}

void EnsureParts(Mesh* mesh) {
  if (mesh->parts.empty()) {
    mesh->parts.push_back({"default", mesh->materials.empty() ? -1 : 0});
  }
  if (mesh->face_part.size() != mesh->F.rows()) {
    mesh->face_part = Eigen::VectorXi::Zero(mesh->F.rows());
  }
}

void AppendMesh(const Mesh& other, Mesh* mesh) {
  const int v0 = mesh->num_vertices(), f0 = mesh->num_faces();
  const int uv0 = static_cast<int>(mesh->UV.rows());
  const int p0 = static_cast<int>(mesh->parts.size());
  const int m0 = static_cast<int>(mesh->materials.size());
  const bool had_uvs = mesh->FUV.rows() == f0 && (f0 > 0 || uv0 > 0);
  const bool keep_uvs = (f0 == 0 || had_uvs) && other.has_uvs();
  const bool keep_colors = (v0 == 0 || mesh->C.rows() == v0) && other.C.rows() == other.V.rows();
  const bool keep_normals = (v0 == 0 || mesh->N.rows() == v0) && other.N.rows() == other.V.rows();

  auto stack = [](Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    Eigen::MatrixXd r(a.rows() + b.rows(), b.cols());
    if (a.rows()) r.topRows(a.rows()) = a;
    r.bottomRows(b.rows()) = b;
    a = std::move(r);
  };
  stack(mesh->V, other.V);
  if (keep_normals)
    stack(mesh->N, other.N);
  else
    mesh->N.resize(0, 3);
  if (keep_colors) {
    Eigen::MatrixXf c(v0 + other.V.rows(), 3);
    if (v0) c.topRows(v0) = mesh->C;
    c.bottomRows(other.V.rows()) = other.C;
    mesh->C = std::move(c);
  } else {
    mesh->C.resize(0, 3);
  }
  Eigen::MatrixXi F(f0 + other.F.rows(), 3);
  if (f0) F.topRows(f0) = mesh->F;
  if (other.F.rows()) F.bottomRows(other.F.rows()) = other.F.array() + v0;
  mesh->F = std::move(F);
  if (keep_uvs) {
    stack(mesh->UV, other.UV);
    Eigen::MatrixXi FUV(mesh->F.rows(), 3);
    if (f0) FUV.topRows(f0) = mesh->FUV;
    if (other.F.rows()) FUV.bottomRows(other.F.rows()) = other.FUV.array() + uv0;
    mesh->FUV = std::move(FUV);
  } else {
    mesh->UV.resize(0, 2);
    mesh->FUV.resize(0, 3);
  }
  for (const auto& m : other.materials) mesh->materials.push_back(m);
  Mesh tmp_other = other;
  EnsureParts(&tmp_other);
  for (auto p : tmp_other.parts) {
    if (p.material >= 0) p.material += m0;
    mesh->parts.push_back(p);
  }
  Eigen::VectorXi fp(mesh->F.rows());
  if (f0) fp.head(f0) = mesh->face_part;
  if (other.F.rows()) fp.tail(other.F.rows()) = tmp_other.face_part.array() + p0;
  mesh->face_part = std::move(fp);
  mesh->morph_targets.clear();
  mesh->animations.clear();
}

std::vector<std::array<int, 3>> TriangulatePolygon(const Eigen::MatrixXd& V,
                                                   const std::vector<int>& poly) {
  std::vector<std::array<int, 3>> tris;
  const int n = static_cast<int>(poly.size());
  if (n < 3) return tris;
  if (n == 3) return {{0, 1, 2}};
  // Newell normal and a 2D frame in the polygon's plane.
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d a = V.row(poly[i]), b = V.row(poly[(i + 1) % n]);
    normal += Eigen::Vector3d((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                              (a.x() - b.x()) * (a.y() + b.y()));
  }
  // Ear clipping costs up to the cube of the corners: a polygon of more than kMaxEarClipCorners
  // (no scan or modeller writes one; a hostile file can) is fanned instead, in linear time.
  constexpr int kMaxEarClipCorners = 512;
  if (normal.norm() == 0 || n > kMaxEarClipCorners) {  // degenerate or huge: fan
    for (int i = 1; i + 1 < n; ++i) tris.push_back({0, i, i + 1});
    return tris;
  }
  normal.normalize();
  const Eigen::Vector3d u = normal.unitOrthogonal(), w = normal.cross(u);
  std::vector<Eigen::Vector2d> p(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d q = V.row(poly[i]);
    p[i] = {q.dot(u), q.dot(w)};
  }
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  };
  std::vector<int> idx(n);
  for (int i = 0; i < n; ++i) idx[i] = i;
  int guard = 0;
  while (idx.size() > 3 && guard++ < 4 * n * n) {
    bool clipped = false;
    const int m = static_cast<int>(idx.size());
    for (int i = 0; i < m; ++i) {
      const int a = idx[(i + m - 1) % m], b = idx[i], c = idx[(i + 1) % m];
      if (cross(p[a], p[b], p[c]) <= 0) continue;  // reflex corner
      bool inside = false;
      for (int j : idx) {
        if (j == a || j == b || j == c) continue;
        if (cross(p[a], p[b], p[j]) >= 0 && cross(p[b], p[c], p[j]) >= 0 &&
            cross(p[c], p[a], p[j]) >= 0) {
          inside = true;
          break;
        }
      }
      if (inside) continue;
      tris.push_back({a, b, c});
      idx.erase(idx.begin() + i);
      clipped = true;
      break;
    }
    if (!clipped) break;  // self-intersecting polygon: finish with a fan below
  }
  for (size_t i = 1; i + 1 < idx.size(); ++i) tris.push_back({idx[0], idx[i], idx[i + 1]});
  return tris;
}

}  // namespace headclone
