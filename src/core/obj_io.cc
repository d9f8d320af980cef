// Wavefront OBJ + MTL, by hand: v (with optional r g b), vt, f with v/vt/vn (negative indices
// allowed), polygons triangulated, g/o/usemtl start parts, mtllib Kd/map_Kd give materials.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/mesh_io.h"
#include "core/texture_files.h"

namespace headclone {
namespace fs = std::filesystem;

namespace {

struct LineError {
  int line;
  std::string message;
};

std::vector<std::string_view> Split(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r') ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

double ParseDouble(std::string_view s, int line) {
  double v = 0;
  // from_chars does not accept a leading '+'.
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    throw LineError{line, "'" + std::string(s) + "' is not a number"};
  }
  if (!std::isfinite(v)) throw LineError{line, "NaN or infinite value"};
  return v;
}

int ParseIndex(std::string_view s, int count, int line, const char* what) {
  int v = 0;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v == 0) {
    throw LineError{line, "bad " + std::string(what) + " index '" + std::string(s) + "'"};
  }
  const int idx = v > 0 ? v - 1 : count + v;
  if (idx < 0 || idx >= count) {
    throw LineError{line, std::string(what) + " index " + std::to_string(v) + " out of range (" +
                              std::to_string(count) + " defined so far)"};
  }
  return idx;
}

struct MtlMaterial {
  Eigen::Vector3f kd{0.8f, 0.8f, 0.8f};
  std::string map_kd;
};

Status ReadMtl(const std::string& obj_path, const std::string& ref,
               std::map<std::string, MtlMaterial>* out) {
  std::string path;
  Status s = ResolveTextureReference(obj_path, ref, &path);  // same folder rules as textures
  if (!s.ok()) return s;
  std::ifstream in(path);
  if (!in) return Status::InputError(obj_path + ": material library '" + ref + "' not found");
  std::string line;
  int n = 0;
  MtlMaterial* cur = nullptr;
  try {
    while (std::getline(in, line)) {
      ++n;
      auto t = Split(line);
      if (t.empty() || t[0][0] == '#') continue;
      if (t[0] == "newmtl" && t.size() >= 2) {
        cur = &(*out)[std::string(t[1])];
      } else if (cur && t[0] == "Kd" && t.size() >= 4) {
        cur->kd = {static_cast<float>(ParseDouble(t[1], n)),
                   static_cast<float>(ParseDouble(t[2], n)),
                   static_cast<float>(ParseDouble(t[3], n))};
      } else if (cur && t[0] == "map_Kd" && t.size() >= 2) {
        cur->map_kd = std::string(t.back());  // options before the file name are ignored
      }
    }
  } catch (const LineError& e) {
    return Status::InputError(path + ":" + std::to_string(e.line) + ": " + e.message);
  }
  return Status::Ok();
}

// One OBJ read: the lines go through ReadLines, then Finish builds the mesh. Faces go to the
// part of the current group and material (g/o and usemtl start a new one), made on first use.
class ObjReader {
 public:
  ObjReader(const std::string& path, const MeshReadOptions& options)
      : path_(path), options_(options) {}

  // Every line of `in`; errors name the line.
  Status ReadLines(std::istream& in) {
    std::string line;
    int n = 0;
    try {
      while (std::getline(in, line)) {
        ++n;
        auto t = Split(line);
        if (t.empty() || t[0][0] == '#') continue;
        if (t[0] == "v") {
          AddVertex(t, n);
        } else if (t[0] == "vt") {
          if (t.size() < 3) throw LineError{n, "texture coordinate needs u and v"};
          UV_.emplace_back(ParseDouble(t[1], n), ParseDouble(t[2], n));
        } else if (t[0] == "f") {
          AddFace(t, n);
        } else if (t[0] == "g" || t[0] == "o") {
          group_ = t.size() >= 2 ? std::string(t[1]) : "default";
          current_part_ = -1;
        } else if (t[0] == "usemtl") {
          usemtl_ = t.size() >= 2 ? std::string(t[1]) : "";
          current_part_ = -1;
        } else if (t[0] == "mtllib" && t.size() >= 2) {
          Status s = ReadMtl(path_, std::string(t[1]), &mtl_);
          if (!s.ok()) return s;
        }
      }
    } catch (const LineError& e) {
      return Status::InputError(path_ + ":" + std::to_string(e.line) + ": " + e.message);
    } catch (const StatusError& e) {
      return e.status;
    }
    return Status::Ok();
  }

  // The mesh of the lines read: faces without texture coordinates (in a file with some) point at
  // one extra (0, 0) entry.
  Status Finish(Mesh* mesh) {
    if (V_.empty()) return Status::InputError(path_ + ": no vertices (empty or not an OBJ file)");
    if (!C_.empty() && C_.size() != V_.size()) {
      return Status::InputError(path_ + ": only some vertices have colours");
    }
    Mesh& m = m_;
    m.V = StackRows<Eigen::MatrixXd>(V_);
    m.F = StackRows<Eigen::MatrixXi>(F_);
    if (!C_.empty()) m.C = StackRows<Eigen::MatrixXf>(C_);
    if (!UV_.empty()) {
      if (faces_without_uv_) UV_.emplace_back(0, 0);
      const int none = static_cast<int>(UV_.size()) - 1;
      m.UV.resize(UV_.size(), 2);
      for (size_t i = 0; i < UV_.size(); ++i) m.UV.row(i) = UV_[i];
      m.FUV.resize(FUV_.size(), 3);
      for (size_t i = 0; i < FUV_.size(); ++i) {
        m.FUV.row(i) = FUV_[i][0] < 0 ? Eigen::RowVector3i(none, none, none) : FUV_[i];
      }
    }
    m.face_part = Eigen::Map<Eigen::VectorXi>(face_part_.data(), face_part_.size());
    if (options_.merge_parts && m.parts.size() > 1) MergeParts(&m);
    EnsureParts(&m);
    Status s = ValidateMesh(m, path_);
    if (!s.ok()) return s;
    *mesh = std::move(m);
    return Status::Ok();
  }

 private:
  // "v x y z [r g b]".
  void AddVertex(const std::vector<std::string_view>& t, int n) {
    if (t.size() < 4) throw LineError{n, "vertex needs 3 coordinates"};
    V_.emplace_back(ParseDouble(t[1], n), ParseDouble(t[2], n), ParseDouble(t[3], n));
    CheckMeshSize(path_, V_.size(), F_.size(), options_);
    if (t.size() >= 7) {
      C_.emplace_back(ParseDouble(t[4], n), ParseDouble(t[5], n), ParseDouble(t[6], n));
    }
  }

  // "f v[/vt[/vn]] ...": the polygon triangulated into the current part.
  void AddFace(const std::vector<std::string_view>& t, int n) {
    if (t.size() < 4) throw LineError{n, "face needs at least 3 vertices"};
    if (current_part_ < 0) current_part_ = PartFor();
    std::vector<int> poly, tpoly;
    for (size_t k = 1; k < t.size(); ++k) {
      std::string_view item = t[k];
      const size_t s1 = item.find('/');
      poly.push_back(ParseIndex(item.substr(0, s1), static_cast<int>(V_.size()), n, "vertex"));
      if (s1 != std::string_view::npos) {
        std::string_view rest = item.substr(s1 + 1);
        std::string_view vt = rest.substr(0, rest.find('/'));
        if (!vt.empty())
          tpoly.push_back(ParseIndex(vt, static_cast<int>(UV_.size()), n, "texture"));
      }
    }
    if (!tpoly.empty() && tpoly.size() != poly.size()) {
      throw LineError{n, "some corners of the face have texture coordinates and some do not"};
    }
    if (tpoly.empty()) faces_without_uv_ = true;
    Eigen::MatrixXd PV(poly.size(), 3);
    for (size_t k = 0; k < poly.size(); ++k) PV.row(k) = V_[poly[k]];
    std::vector<int> local(poly.size());
    for (size_t k = 0; k < poly.size(); ++k) local[k] = static_cast<int>(k);
    for (auto tri : TriangulatePolygon(PV, local)) {
      F_.emplace_back(poly[tri[0]], poly[tri[1]], poly[tri[2]]);
      if (tpoly.empty())
        FUV_.emplace_back(-1, -1, -1);
      else
        FUV_.emplace_back(tpoly[tri[0]], tpoly[tri[1]], tpoly[tri[2]]);
      face_part_.push_back(current_part_);
    }
    CheckMeshSize(path_, V_.size(), F_.size(), options_);
  }

  // The part of the current group and material, made (with its material, texture loaded) on
  // first use; a group name used with several materials gets "_2", "_3", ... appended.
  int PartFor() {
    auto key = std::make_pair(group_, usemtl_);
    auto it = part_index_.find(key);
    if (it != part_index_.end()) return it->second;
    int material = -1;
    if (!usemtl_.empty()) {
      auto mi = material_index_.find(usemtl_);
      if (mi == material_index_.end()) {
        Material mat;
        mat.name = usemtl_;
        auto found = mtl_.find(usemtl_);
        if (found != mtl_.end()) {
          mat.base_color = found->second.kd;
          if (!found->second.map_kd.empty()) {
            LoadTextureInto(path_, found->second.map_kd, options_, &texture_cache_, &mat);
          }
        }
        m_.materials.push_back(std::move(mat));
        mi = material_index_.emplace(usemtl_, static_cast<int>(m_.materials.size()) - 1).first;
      }
      material = mi->second;
    }
    std::string name = group_;
    for (int k = 2; part_names_.count(name); ++k) name = group_ + "_" + std::to_string(k);
    part_names_.insert(name);
    m_.parts.push_back({name, material});
    return part_index_[key] = static_cast<int>(m_.parts.size()) - 1;
  }

  const std::string& path_;
  const MeshReadOptions& options_;
  std::vector<Eigen::RowVector3d> V_;
  std::vector<Eigen::RowVector3f> C_;
  std::vector<Eigen::RowVector2d> UV_;
  std::vector<Eigen::RowVector3i> F_, FUV_;
  std::vector<int> face_part_;
  std::map<std::string, MtlMaterial> mtl_;
  Mesh m_;  // its materials and parts as they are made
  std::map<std::string, int> material_index_;
  std::map<std::pair<std::string, std::string>, int> part_index_;
  std::set<std::string> part_names_;
  std::string group_ = "default", usemtl_;
  int current_part_ = -1;
  bool faces_without_uv_ = false;
  TextureCache texture_cache_;
};

// `name` with spaces and tabs made '_' (OBJ and MTL names end at a blank).
std::string WithoutBlanks(std::string name) {
  for (auto& c : name)
    if (c == ' ' || c == '\t') c = '_';
  return name;
}

// The material names the MTL defines: "material<i>" for an unnamed one, blanks made '_', a name
// taken already made unique with "_<i>".
std::vector<std::string> MtlNames(const Mesh& mesh) {
  std::vector<std::string> mat_names(mesh.materials.size());
  std::set<std::string> used;
  for (size_t i = 0; i < mesh.materials.size(); ++i) {
    // Appended, not "literal" + std::to_string: that trips GCC 12's -Wrestrict false positive
    // (GCC bug 105329).
    std::string name = "material";
    if (mesh.materials[i].name.empty())
      name += std::to_string(i);
    else
      name = mesh.materials[i].name;
    name = WithoutBlanks(name);
    while (used.count(name)) (name += '_') += std::to_string(i);
    used.insert(name);
    mat_names[i] = name;
  }
  return mat_names;
}

// The .mtl text: a newmtl block per material, with map_Kd naming its texture file when it has one.
std::string MtlText(const Mesh& mesh, const std::vector<std::string>& mat_names,
                    const TextureFiles& textures, const MeshWriteOptions& options) {
  fmt::memory_buffer mtl;
  fmt::format_to(std::back_inserter(mtl), "# {}\n", options.generator);
  for (size_t i = 0; i < mesh.materials.size(); ++i) {
    const auto& kd = mesh.materials[i].base_color;
    fmt::format_to(std::back_inserter(mtl),
                   "newmtl {}\nKa 0 0 0\nKd {:.4g} {:.4g} {:.4g}\nKs 0 0 0\nillum 1\n",
                   mat_names[i], kd.x(), kd.y(), kd.z());
    if (!textures.file_of_material[i].empty()) {
      fmt::format_to(std::back_inserter(mtl), "map_Kd {}\n", textures.file_of_material[i]);
    }
    fmt::format_to(std::back_inserter(mtl), "\n");
  }
  return fmt::to_string(mtl);
}

// The .obj text: the vertices (with their colours when every vertex has one), the texture
// coordinates, then per part a "g" line, its "usemtl" and its faces.
std::string ObjText(const Mesh& mesh, const std::vector<std::string>& mat_names,
                    const std::string& mtl_name, const MeshWriteOptions& options) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "# {}: {} vertices, {} triangles\n", options.generator,
                 mesh.num_vertices(), mesh.num_faces());
  if (!mesh.materials.empty()) fmt::format_to(std::back_inserter(out), "mtllib {}\n", mtl_name);
  const bool colors = mesh.C.rows() == mesh.V.rows() && mesh.C.rows() > 0;
  for (int i = 0; i < mesh.V.rows(); ++i) {
    if (colors) {
      fmt::format_to(std::back_inserter(out), "v {:.7g} {:.7g} {:.7g} {:.4g} {:.4g} {:.4g}\n",
                     mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2), mesh.C(i, 0), mesh.C(i, 1),
                     mesh.C(i, 2));
    } else {
      fmt::format_to(std::back_inserter(out), "v {:.7g} {:.7g} {:.7g}\n", mesh.V(i, 0),
                     mesh.V(i, 1), mesh.V(i, 2));
    }
  }
  const bool uv = mesh.has_uvs();
  if (uv) {
    for (int i = 0; i < mesh.UV.rows(); ++i)
      fmt::format_to(std::back_inserter(out), "vt {:.7g} {:.7g}\n", mesh.UV(i, 0), mesh.UV(i, 1));
  }
  for (size_t p = 0; p < mesh.parts.size(); ++p) {
    const std::string gname = WithoutBlanks(mesh.parts[p].name);
    fmt::format_to(std::back_inserter(out), "g {}\n", gname.empty() ? "default" : gname);
    if (mesh.parts[p].material >= 0)
      fmt::format_to(std::back_inserter(out), "usemtl {}\n", mat_names[mesh.parts[p].material]);
    for (int f = 0; f < mesh.F.rows(); ++f) {
      if (mesh.face_part[f] != static_cast<int>(p)) continue;
      if (uv) {
        fmt::format_to(std::back_inserter(out), "f {}/{} {}/{} {}/{}\n", mesh.F(f, 0) + 1,
                       mesh.FUV(f, 0) + 1, mesh.F(f, 1) + 1, mesh.FUV(f, 1) + 1, mesh.F(f, 2) + 1,
                       mesh.FUV(f, 2) + 1);
      } else {
        fmt::format_to(std::back_inserter(out), "f {} {} {}\n", mesh.F(f, 0) + 1, mesh.F(f, 1) + 1,
                       mesh.F(f, 2) + 1);
      }
    }
  }
  return fmt::to_string(out);
}

}  // namespace

Status ReadObj(const std::string& path, Mesh* mesh, const MeshReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::InputError(path + ": no such file");
  ObjReader reader(path, options);
  if (Status s = reader.ReadLines(in); !s.ok()) return s;
  return reader.Finish(mesh);
}

Status WriteObj(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options) {
  Status s = ValidateMesh(mesh, path);
  if (!s.ok()) return Status::InvalidArgument(s.message());
  TextureFiles textures;
  s = WriteTexturesBeside(path, mesh, options, &textures);
  if (!s.ok()) return s;
  const fs::path obj(path);
  const std::string mtl_name = obj.stem().string() + ".mtl";
  const std::string mtl_path = (obj.parent_path() / mtl_name).string();
  const std::vector<std::string> mat_names = MtlNames(mesh);
  if (!mesh.materials.empty()) {
    s = WriteTextFileAtomically(mtl_path, MtlText(mesh, mat_names, textures, options));
    if (!s.ok()) {
      RemoveTextureFiles(textures);
      return s;
    }
    textures.written.push_back(mtl_path);
  }
  s = WriteTextFileAtomically(path, ObjText(mesh, mat_names, mtl_name, options));
  if (!s.ok()) RemoveTextureFiles(textures);
  return s;
}

}  // namespace headclone
