// VRML97 and Open Inventor writers, by hand: both formats are simple text and the writer must be
// byte-deterministic (vrml_read.cc reads them through Coin3D).
#include <fmt/format.h>

#include <cctype>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/mesh_io.h"
#include "core/texture_files.h"

namespace headclone {

namespace {

// Vertex and UV arrays are written once and shared by every part (DEF/USE), so the reader gets the
// same vertex count back. "<indent><node> { point [", a row of P per line, "<indent>] }".
void AppendPointList(fmt::memory_buffer& out, const char* node, const Eigen::MatrixXd& P,
                     const std::string& indent) {
  fmt::format_to(std::back_inserter(out), "{}{} {{ point [\n", indent, node);
  for (int i = 0; i < P.rows(); ++i) {
    fmt::format_to(std::back_inserter(out), "{}  ", indent);
    for (int c = 0; c < P.cols(); ++c)
      fmt::format_to(std::back_inserter(out), "{}{:.7g}", c > 0 ? " " : "", P(i, c));
    fmt::format_to(std::back_inserter(out), "{}\n", i + 1 < P.rows() ? "," : "");
  }
  fmt::format_to(std::back_inserter(out), "{}] }}\n", indent);
}

// "<indent><field> [", the faces of `part` (rows of I, -1 terminated), "<indent>]".
void AppendIndexList(fmt::memory_buffer& out, const char* field, const Eigen::MatrixXi& I,
                     const Eigen::VectorXi& part_of, int part, const std::string& indent) {
  fmt::format_to(std::back_inserter(out), "{}{} [\n", indent, field);
  bool first = true;
  for (int f = 0; f < I.rows(); ++f) {
    if (part_of[f] != part) continue;
    fmt::format_to(std::back_inserter(out), "{}{}  {} {} {} -1", first ? "" : ",\n", indent,
                   I(f, 0), I(f, 1), I(f, 2));
    first = false;
  }
  fmt::format_to(std::back_inserter(out), "\n{}]\n", indent);
}

// The parts a writer writes: those with faces, and the first always (it carries the shared
// coordinates).
bool PartWritten(const Mesh& mesh, size_t p) {
  return p == 0 || mesh.PartFaceCount(static_cast<int>(p)) > 0;
}

// What both writers do around their scene: check the mesh, write its textures beside `path`,
// start the text with the format's `header` line and a comment (the generator, the counts);
// `scene` appends the rest; the text is written atomically, the textures removed if it fails.
Status WriteSceneText(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options,
                      const char* header,
                      void (*scene)(const Mesh& mesh, const TextureFiles& textures,
                                    fmt::memory_buffer& out)) {
  Status s = ValidateMesh(mesh, path);
  if (!s.ok()) return Status::InvalidArgument(s.message());
  TextureFiles textures;
  s = WriteTexturesBeside(path, mesh, options, &textures);
  if (!s.ok()) return s;
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "{}\n# {}: {} vertices, {} triangles\n", header,
                 options.generator, mesh.num_vertices(), mesh.num_faces());
  scene(mesh, textures, out);
  s = WriteTextFileAtomically(path, fmt::to_string(out));
  if (!s.ok()) RemoveTextureFiles(textures);
  return s;
}

std::string SafeName(const std::string& name) {
  // VRML/Inventor DEF names: no leading digit, no spaces or special characters.
  std::string out;
  for (char ch : name)
    out += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_') ? ch : '_';
  if (out.empty() || std::isdigit(static_cast<unsigned char>(out[0]))) out = "_" + out;
  return out;
}

// "M_<material>" (unique per material index), so names survive a round trip and never clash
// with the parts' DEF names.
std::string AppearanceName(const Mesh& mesh, int material) {
  const std::string& n = mesh.materials[material].name;
  for (int i = 0; i < material; ++i)
    if (mesh.materials[i].name == n) return SafeName("M_" + n + "_" + std::to_string(material));
  return SafeName("M_" + (n.empty() ? "material" + std::to_string(material) : n));
}

// VRML97: a Shape per part, each with its appearance (DEF on first use, USE after) and an
// IndexedFaceSet; the first part's defines the shared coordinates.
void AppendVrmlScene(const Mesh& mesh, const TextureFiles& textures, fmt::memory_buffer& out) {
  const bool uv = mesh.has_uvs();
  std::vector<bool> written_appearance(mesh.materials.size(), false);
  for (size_t p = 0; p < mesh.parts.size(); ++p) {
    const Part& part = mesh.parts[p];
    if (!PartWritten(mesh, p)) continue;
    fmt::format_to(std::back_inserter(out), "DEF {} Shape {{\n", SafeName(part.name));
    if (part.material >= 0 && written_appearance[part.material]) {
      // The appearance node carries the material's name; later parts share it with USE.
      fmt::format_to(std::back_inserter(out), "  appearance USE {}\n",
                     AppearanceName(mesh, part.material));
    } else if (part.material >= 0) {
      written_appearance[part.material] = true;
      const Material& m = mesh.materials[part.material];
      fmt::format_to(
          std::back_inserter(out),
          "  appearance DEF {} Appearance {{\n    material Material {{ diffuseColor {:.4g} "
          "{:.4g} {:.4g} }}\n",
          AppearanceName(mesh, part.material), m.base_color.x(), m.base_color.y(),
          m.base_color.z());
      if (!textures.file_of_material[part.material].empty()) {
        fmt::format_to(std::back_inserter(out), "    texture ImageTexture {{ url \"{}\" }}\n",
                       textures.file_of_material[part.material]);
      }
      fmt::format_to(std::back_inserter(out), "  }}\n");
    }
    fmt::format_to(std::back_inserter(out),
                   "  geometry IndexedFaceSet {{\n    solid FALSE\n    creaseAngle 1.2\n");
    if (p == 0) {
      AppendPointList(out, "coord DEF HC_COORD Coordinate", mesh.V, "    ");
      if (uv) AppendPointList(out, "texCoord DEF HC_UV TextureCoordinate", mesh.UV, "    ");
    } else {
      fmt::format_to(std::back_inserter(out), "    coord USE HC_COORD\n");
      if (uv) fmt::format_to(std::back_inserter(out), "    texCoord USE HC_UV\n");
    }
    AppendIndexList(out, "coordIndex", mesh.F, mesh.face_part, static_cast<int>(p), "    ");
    if (uv)
      AppendIndexList(out, "texCoordIndex", mesh.FUV, mesh.face_part, static_cast<int>(p), "    ");
    fmt::format_to(std::back_inserter(out), "  }}\n}}\n");
  }
}

// Open Inventor: one Separator with the unit node (Units MILLIMETERS) and the shared
// coordinates, then a Separator per part with its
// material and an IndexedFaceSet.
void AppendInventorScene(const Mesh& mesh, const TextureFiles& textures, fmt::memory_buffer& out) {
  const bool uv = mesh.has_uvs();
  fmt::format_to(std::back_inserter(out),
                 "Separator {{\n  DEF {} Units {{ units MILLIMETERS }}\n  ShapeHints {{ "
                 "vertexOrdering COUNTERCLOCKWISE shapeType UNKNOWN_SHAPE_TYPE creaseAngle 1.2 }}\n",
                 kUnitNodeName);
  AppendPointList(out, "Coordinate3", mesh.V, "  ");
  if (uv) AppendPointList(out, "TextureCoordinate2", mesh.UV, "  ");
  for (size_t p = 0; p < mesh.parts.size(); ++p) {
    const Part& part = mesh.parts[p];
    if (!PartWritten(mesh, p)) continue;
    fmt::format_to(std::back_inserter(out), "  DEF {} Separator {{\n", SafeName(part.name));
    if (part.material >= 0) {
      const Material& m = mesh.materials[part.material];
      fmt::format_to(std::back_inserter(out),
                     "    Material {{ diffuseColor {:.4g} {:.4g} {:.4g} }}\n", m.base_color.x(),
                     m.base_color.y(), m.base_color.z());
      if (!textures.file_of_material[part.material].empty()) {
        fmt::format_to(std::back_inserter(out), "    Texture2 {{ filename \"{}\" }}\n",
                       textures.file_of_material[part.material]);
      }
    }
    fmt::format_to(std::back_inserter(out), "    IndexedFaceSet {{\n");
    AppendIndexList(out, "coordIndex", mesh.F, mesh.face_part, static_cast<int>(p), "      ");
    if (uv)
      AppendIndexList(out, "textureCoordIndex", mesh.FUV, mesh.face_part, static_cast<int>(p),
                      "      ");
    fmt::format_to(std::back_inserter(out), "    }}\n  }}\n");
  }
  fmt::format_to(std::back_inserter(out), "}}\n");
}

// The VRML scene in metres: its millimetres under the unit node (kUnitNodeName).
void AppendVrmlSceneInMetres(const Mesh& mesh, const TextureFiles& textures,
                             fmt::memory_buffer& out) {
  fmt::format_to(std::back_inserter(out),
                 "DEF {} Transform {{\n  scale 0.001 0.001 0.001\n  children [\n", kUnitNodeName);
  AppendVrmlScene(mesh, textures, out);
  fmt::format_to(std::back_inserter(out), "  ]\n}}\n");
}

}  // namespace

Status WriteVrml(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options) {
  return WriteSceneText(path, mesh, options, "#VRML V2.0 utf8", AppendVrmlSceneInMetres);
}

Status WriteInventor(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options) {
  return WriteSceneText(path, mesh, options, "#Inventor V2.1 ascii", AppendInventorScene);
}

}  // namespace headclone
