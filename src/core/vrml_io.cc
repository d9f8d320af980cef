// VRML97 and Open Inventor: reading through Coin3D (the only file that includes it), writing by
// hand (both formats are simple text and the writer must be byte-deterministic).
#include <Inventor/SbMatrix.h>
#include <Inventor/SoDB.h>
#include <Inventor/SoFullPath.h>
#include <Inventor/SoInput.h>
#include <Inventor/VRMLnodes/SoVRMLAppearance.h>
#include <Inventor/VRMLnodes/SoVRMLCoordinate.h>
#include <Inventor/VRMLnodes/SoVRMLImageTexture.h>
#include <Inventor/VRMLnodes/SoVRMLIndexedFaceSet.h>
#include <Inventor/VRMLnodes/SoVRMLMaterial.h>
#include <Inventor/VRMLnodes/SoVRMLPointSet.h>
#include <Inventor/VRMLnodes/SoVRMLShape.h>
#include <Inventor/VRMLnodes/SoVRMLTextureCoordinate.h>
#include <Inventor/VRMLnodes/SoVRMLTransform.h>
#include <Inventor/actions/SoCallbackAction.h>
#include <Inventor/errors/SoDebugError.h>
#include <Inventor/errors/SoReadError.h>
#include <Inventor/nodes/SoCoordinate3.h>
#include <Inventor/nodes/SoGroup.h>
#include <Inventor/nodes/SoIndexedFaceSet.h>
#include <Inventor/nodes/SoMaterial.h>
#include <Inventor/nodes/SoSeparator.h>
#include <Inventor/nodes/SoTexture2.h>
#include <Inventor/nodes/SoTextureCoordinate2.h>
#include <Inventor/nodes/SoUnits.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>

#include "core/atomic_file.h"
#include "core/mesh_io.h"
#include "core/texture_files.h"

namespace headclone {
namespace fs = std::filesystem;

namespace {

std::mutex coin_mutex;  // Coin's database and error handlers are process-global

// VRML97's unit is the metre, and so is Open Inventor's when a Units node names one; headclone's
// is the millimetre. The writers keep the millimetres and put them under a node of this name
// that scales them to metres for other programs (VRML: a Transform, Inventor: a Units node);
// the reader makes that node neutral, so headclone reads back exactly the millimetres it wrote.
constexpr const char* kUnitNodeName = "HC_MILLIMETRES";

void CollectReadError(const SoError* error, void* data) {
  auto* messages = static_cast<std::string*>(data);
  if (messages->size() < 2000) *messages += std::string(error->getDebugString().getString()) + "\n";
}

void LogDebugError(const SoError* error, void*) {
  spdlog::debug("coin: {}", error->getDebugString().getString());
}

// Turns Coin's "Coin read error: ... Occurred at line 12 in '/x.wrl'" into one readable sentence.
std::string FirstReadError(const std::string& messages) {
  std::string first = messages.substr(0, messages.find("\n\n"));
  for (auto& c : first)
    if (c == '\n') c = ' ';
  while (!first.empty() && first.back() == ' ') first.pop_back();
  return first;
}

struct ShapeInfo {
  std::string name;
  Eigen::Vector3f color{0.8f, 0.8f, 0.8f};
  bool has_color = false;
  std::string texture_ref;    // as written in the file
  std::string material_name;  // from a headclone-written appearance name, or ""
};

struct Collector {
  std::string path;
  MeshReadOptions options;
  Mesh mesh;
  std::vector<Eigen::RowVector3d> V;
  std::vector<Eigen::RowVector2d> UV;
  std::vector<Eigen::RowVector3i> F, FUV;
  std::vector<int> face_part;
  std::map<std::pair<const void*, std::string>, int> vertex_block;  // (coords, matrix) -> offset
  std::map<const void*, int> uv_block;
  std::map<std::string, int> material_of_key;
  TextureCache texture_cache;
  std::set<std::string> part_names;
  std::map<std::string, int> next_suffix;
  bool any_uv = false;
  int shape_counter = 0;
  long node_visits = 0;
  std::map<std::string, std::string> original_of;  // absolute path Coin saw -> the file's text

  // The reference as the file wrote it (the pre-scan gave Coin absolute paths).
  std::string OriginalReference(const std::string& seen) const {
    const auto it = original_of.find(seen);
    return it == original_of.end() ? seen : it->second;
  }
  Status status;

  // "IndexedFaceSet 'name'" (or '#N') for messages; counts the shapes.
  std::string ShapeLabel(const ShapeInfo& info) {
    ++shape_counter;
    return "IndexedFaceSet '" +
           (info.name.empty() ? "#" + std::to_string(shape_counter) : info.name) + "'";
  }

  std::string UniquePartName(std::string name) {
    if (name.empty()) name = "shape" + std::to_string(shape_counter);
    std::string candidate = name;
    // The next suffix to try per name: many shapes of one name (a USEd shape) stay linear.
    int& k = next_suffix.emplace(name, 2).first->second;
    for (; part_names.count(candidate); ++k) candidate = name + "_" + std::to_string(k);
    part_names.insert(candidate);
    return candidate;
  }

  // One material per distinct look; textures decoded once per file.
  int MaterialFor(const ShapeInfo& info) {
    if (info.texture_ref.empty() && !info.has_color) return -1;
    const std::string key =
        info.material_name + "|" + info.texture_ref +
        fmt::format("|{},{},{}", info.color.x(), info.color.y(), info.color.z());
    auto it = material_of_key.find(key);
    if (it != material_of_key.end()) return it->second;
    Material m;
    m.name = info.material_name.empty() ? "material" + std::to_string(mesh.materials.size())
                                        : info.material_name;
    m.base_color = info.has_color ? info.color : Eigen::Vector3f(1, 1, 1);
    if (!info.texture_ref.empty())
      LoadTextureInto(path, info.texture_ref, options, &texture_cache, &m);
    mesh.materials.push_back(std::move(m));
    return material_of_key[key] = static_cast<int>(mesh.materials.size()) - 1;
  }

  int AddVertices(const void* key, const SbMatrix& matrix, int n,
                  const std::function<SbVec3f(int)>& point, const std::string& what) {
    std::string mkey(reinterpret_cast<const char*>(matrix[0]), sizeof(float) * 16);
    auto it = vertex_block.find({key, mkey});
    if (it != vertex_block.end()) return it->second;
    const int offset = static_cast<int>(V.size());
    for (int i = 0; i < n; ++i) {
      SbVec3f p = point(i), q;
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
        throw StatusError{Status::InputError(path + ": " + what + ": point " + std::to_string(i) +
                                             " is NaN or infinite")};
      }
      matrix.multVecMatrix(p, q);
      V.emplace_back(q[0], q[1], q[2]);
      CheckMeshSize(path, V.size(), F.size(), options);
    }
    vertex_block[{key, mkey}] = offset;
    return offset;
  }

  int AddUvs(const void* key, int n, const std::function<SbVec2f(int)>& uv,
             const std::string& what) {
    auto it = uv_block.find(key);
    if (it != uv_block.end()) return it->second;
    const int offset = static_cast<int>(UV.size());
    for (int i = 0; i < n; ++i) {
      SbVec2f t = uv(i);
      if (!std::isfinite(t[0]) || !std::isfinite(t[1])) {
        throw StatusError{Status::InputError(path + ": " + what + ": texture coordinate " +
                                             std::to_string(i) + " is NaN or infinite")};
      }
      UV.emplace_back(t[0], t[1]);
    }
    return uv_block[key] = offset;
  }

  // Adds the polygons of one indexed face set (coordIndex / texCoordIndex with -1 separators).
  void AddFaces(const std::string& what, const int32_t* ci, int nci, const int32_t* ti, int nti,
                int vbase, int nv, int uvbase, int nuv, bool ccw, const ShapeInfo& info) {
    const bool per_vertex_uv = nuv > 0 && nti == 0;
    const bool indexed_uv = nuv > 0 && nti > 0;
    if (indexed_uv && nti != nci && !(nti == nci - 1 && ci[nci - 1] == -1) &&
        !(nci == nti - 1 && ti[nti - 1] == -1)) {
      throw StatusError{Status::InputError(path + ": " + what + ": texCoordIndex has " +
                                           std::to_string(nti) + " entries but coordIndex has " +
                                           std::to_string(nci) + " (mismatched index lists)")};
    }
    if (nuv > 0) any_uv = true;
    const int part = static_cast<int>(mesh.parts.size());
    mesh.parts.push_back({UniquePartName(info.name), MaterialFor(info)});
    std::vector<int> poly, tpoly;
    int face_no = 0;
    auto flush = [&]() {
      if (poly.size() >= 3) {
        Eigen::MatrixXd PV(poly.size(), 3);
        for (size_t k = 0; k < poly.size(); ++k) PV.row(k) = V[vbase + poly[k]];
        std::vector<int> local(poly.size());
        for (size_t k = 0; k < poly.size(); ++k) local[k] = static_cast<int>(k);
        for (auto t : TriangulatePolygon(PV, local)) {
          if (!ccw) std::swap(t[1], t[2]);
          F.emplace_back(vbase + poly[t[0]], vbase + poly[t[1]], vbase + poly[t[2]]);
          CheckMeshSize(path, V.size(), F.size(), options);
          if (indexed_uv || per_vertex_uv) {
            const std::vector<int>& tp = indexed_uv ? tpoly : poly;
            FUV.emplace_back(uvbase + tp[t[0]], uvbase + tp[t[1]], uvbase + tp[t[2]]);
          } else {
            FUV.emplace_back(-1, -1, -1);
          }
          face_part.push_back(part);
        }
      } else if (!poly.empty()) {
        spdlog::warn("{}: {}: face {} has fewer than 3 vertices; skipped", path, what, face_no);
      }
      poly.clear();
      tpoly.clear();
      ++face_no;
    };
    for (int i = 0; i < nci; ++i) {
      if (ci[i] < -1 || (indexed_uv && i < nti && ti[i] < -1)) {
        throw StatusError{Status::InputError(
            path + ": " + what + ": " + (ci[i] < -1 ? "coordIndex" : "texCoordIndex") + " entry " +
            std::to_string(i) + " is " + std::to_string(ci[i] < -1 ? ci[i] : ti[i]) +
            " (only -1 may end a face)")};
      }
      if (ci[i] < 0) {
        if (indexed_uv && i < nti && ti[i] >= 0) {
          throw StatusError{Status::InputError(path + ": " + what + ": face " +
                                               std::to_string(face_no) +
                                               " ends at different places in coordIndex and "
                                               "texCoordIndex (mismatched index lists)")};
        }
        flush();
        continue;
      }
      if (ci[i] >= nv) {
        throw StatusError{Status::InputError(
            path + ": " + what + ": coordIndex entry " + std::to_string(i) + " is " +
            std::to_string(ci[i]) + ", out of range for " + std::to_string(nv) + " points")};
      }
      if (per_vertex_uv && ci[i] >= nuv) {
        throw StatusError{Status::InputError(path + ": " + what + ": only " + std::to_string(nuv) +
                                             " texture coordinates for per-vertex mapping")};
      }
      poly.push_back(ci[i]);
      if (indexed_uv) {
        const int t = i < nti ? ti[i] : -1;
        if (t < 0 || t >= nuv) {
          throw StatusError{Status::InputError(path + ": " + what + ": texCoordIndex entry " +
                                               std::to_string(i) + " is " + std::to_string(t) +
                                               ", out of range for " + std::to_string(nuv) +
                                               " texture coordinates")};
        }
        tpoly.push_back(t);
      }
    }
    flush();
  }
};

// ------------------------------------------------------------------ before Coin sees the file

// Nesting of { and [ that a file may have: Coin's parser recurses once per level and overflows
// the stack somewhere past 6,000 nested nodes (a Transform is two levels); real files have tens.
constexpr int kMaxNesting = 1000;
// Nodes one traversal may visit: DEF/USE can make a small file a graph with exponentially many
// paths; a scan's file has a few hundred nodes.
constexpr long kMaxNodeVisits = 2'000'000;
// Fields whose strings Coin opens as files while it parses (ImageTexture, Inline, Anchor,
// AudioClip, MovieTexture url; Texture2, Image filename; Texture3 filenames; File name).
const std::set<std::string> kFileFields = {"url", "filename", "filenames", "name"};

std::string Excerpt(const std::string& s) { return s.size() <= 80 ? s : s.substr(0, 77) + "..."; }

// Checks the text of a VRML97 or Inventor file before Coin parses it, because Coin opens the files
// its URLs name itself while parsing (a FIFO there blocks forever, a path outside the folder is
// read) and recurses once per nesting level: every string a file field holds follows
// ResolveFileReference's rules, the nesting stays within kMaxNesting, and no number is beyond
// float range (Coin reads those as 0). Compressed and binary files are refused: their strings
// cannot be checked here.
Status PrescanText(const std::string& path, std::string* for_coin,
                   std::map<std::string, std::string>* original_of) {
  std::string t;
  if (Status s = ReadWholeFile(path, uintmax_t{1} << 31, "a VRML file", &t); !s.ok()) return s;
  if (t.size() >= 2 && static_cast<unsigned char>(t[0]) == 0x1f &&
      static_cast<unsigned char>(t[1]) == 0x8b)
    return Status::InputError(path + ": gzip-compressed; decompress it first (gunzip)");
  if (t.rfind("BZh", 0) == 0)
    return Status::InputError(path + ": bzip2-compressed; decompress it first (bunzip2)");
  const std::string first_line = t.substr(0, t.find('\n'));
  // (Coin takes a memory buffer without a header for Inventor: the header is checked here.)
  if (first_line.rfind("#VRML V", 0) != 0 && first_line.rfind("#Inventor V", 0) != 0)
    return Status::InputError(path + ": not a VRML97 or Open Inventor file (bad header)");
  if (first_line.rfind("#Inventor", 0) == 0 && first_line.find("binary") != std::string::npos)
    return Status::InputError(path + ": a binary Open Inventor file; save it as ASCII");

  int depth = 0, line = 1;
  bool watch = false, in_list = false;  // after a file field / inside its [ ] list
  std::string field;
  // Checks a file field's string at t[from, to) and has Coin see it as the absolute path it
  // resolves to (Coin tries a name as given, in the working folder, before the model's folder).
  struct Replacement {
    size_t from, to;
    std::string text;
  };
  std::vector<Replacement> replacements;
  auto check = [&](const std::string& value, size_t from, size_t to) {
    std::string resolved;
    Status s =
        ResolveFileReference(path, fmt::format("line {}: {}", line, field), value, &resolved);
    if (!s.ok()) return s;
    std::error_code e;
    const std::string absolute = fs::absolute(resolved, e).lexically_normal().string();
    std::string quoted = "\"";
    for (const char ch : absolute) {
      if (ch == '"' || ch == '\\') quoted += '\\';
      quoted += ch;
    }
    quoted += '"';
    replacements.push_back({from, to, quoted});
    (*original_of)[absolute] = value;
    return Status::Ok();
  };
  auto is_delim = [](char c) {
    return std::isspace(static_cast<unsigned char>(c)) || c == '{' || c == '}' || c == '[' ||
           c == ']' || c == '"' || c == ',' || c == '#' || c == '=';
  };
  const size_t n = t.size();
  for (size_t i = 0; i < n;) {
    const char c = t[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '#') {
      while (i < n && t[i] != '\n') ++i;
    } else if (c == '"') {
      std::string value;
      const int start_line = line;
      const size_t from = i;
      for (++i; i < n && t[i] != '"'; ++i) {
        if (t[i] == '\\' && i + 1 < n) ++i;
        if (t[i] == '\n') ++line;
        value += t[i];
      }
      if (i >= n) break;  // unterminated: Coin's parser reports it
      ++i;
      if (watch) {
        const int here = line;
        line = start_line;
        Status s = check(value, from, i);
        line = here;
        if (!s.ok()) return s;
        if (!in_list) watch = false;
      }
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxNesting) {
        return Status::InputError(fmt::format(
            "{}: line {}: nested more than {} levels deep ({{ and [), more than headclone reads",
            path, line, kMaxNesting));
      }
      if (c == '[' && watch) {
        in_list = true;
      } else {
        watch = in_list = false;
      }
      ++i;
    } else if (c == '}' || c == ']') {
      if (depth > 0) --depth;
      if (c == ']' || in_list) watch = in_list = false;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c)) || c == ',') {
      ++i;
    } else if (c == '=') {  // an Inventor field connection (Coin leaks when its parse fails)
      return Status::InputError(fmt::format(
          "{}: line {}: field connections ('=') are not read; remove them", path, line));
    } else {
      const size_t b = i;
      while (i < n && !is_delim(t[i])) ++i;
      const std::string word = t.substr(b, i - b);
      // A number beyond float range (it needs an exponent or 39 digits).
      if ((std::isdigit(static_cast<unsigned char>(word[0])) || word[0] == '-' || word[0] == '+' ||
           word[0] == '.') &&
          (word.size() > 38 || word.find_first_of("eE") != std::string::npos)) {
        char* end = nullptr;
        const double v = std::strtod(word.c_str(), &end);
        if (end == word.c_str() + word.size() &&
            (std::fabs(v) > std::numeric_limits<float>::max() || std::isinf(v))) {
          return Status::InputError(
              fmt::format("{}: line {}: the number {} is beyond the range "
                          "of a float",
                          path, line, Excerpt(word)));
        }
      }
      if (watch) {  // an unquoted string (Inventor allows them)
        Status s = check(word, b, i);
        if (!s.ok()) return s;
        if (!in_list) watch = false;
      } else {
        watch = kFileFields.count(word) > 0;
        if (watch) field = word;
      }
    }
  }
  for_coin->clear();
  size_t at = 0;
  for (const Replacement& r : replacements) {
    for_coin->append(t, at, r.from - at);
    *for_coin += r.text;
    at = r.to;
  }
  for_coin->append(t, at, std::string::npos);
  return Status::Ok();
}

// Looks up the Shape node above a VRML geometry and reads its appearance.
ShapeInfo VrmlShapeInfo(const SoFullPath* path, SoNode* geometry) {
  ShapeInfo info;
  SoVRMLShape* shape = nullptr;
  for (int i = path->getLength() - 1; i >= 0; --i) {
    if (path->getNode(i)->isOfType(SoVRMLShape::getClassTypeId())) {
      shape = static_cast<SoVRMLShape*>(path->getNode(i));
      break;
    }
  }
  info.name = geometry->getName().getString();
  if (!shape) return info;
  if (shape->getName().getLength() > 0) info.name = shape->getName().getString();
  auto* app = static_cast<SoVRMLAppearance*>(shape->appearance.getValue());
  if (!app || !app->isOfType(SoVRMLAppearance::getClassTypeId())) return info;
  const std::string app_name = app->getName().getString();
  if (app_name.rfind("M_", 0) == 0) info.material_name = app_name.substr(2);
  if (auto* mat = static_cast<SoVRMLMaterial*>(app->material.getValue());
      mat && mat->isOfType(SoVRMLMaterial::getClassTypeId())) {
    const SbColor c = mat->diffuseColor.getValue();
    info.color = {c[0], c[1], c[2]};
    info.has_color = true;
  }
  if (auto* tex = static_cast<SoVRMLImageTexture*>(app->texture.getValue());
      tex && tex->isOfType(SoVRMLImageTexture::getClassTypeId()) && tex->url.getNum() > 0) {
    info.texture_ref = tex->url[0].getString();
  }
  return info;
}

// Inventor keeps appearance in traversal state: look left of the path for Texture2/Material nodes.
ShapeInfo InventorShapeInfo(const SoFullPath* path, SoNode* geometry) {
  ShapeInfo info;
  info.name = geometry->getName().getString();
  bool got_tex = false, got_mat = false;
  for (int depth = path->getLength() - 2; depth >= 0 && !(got_tex && got_mat); --depth) {
    auto* group = static_cast<SoGroup*>(path->getNode(depth));
    if (!group->isOfType(SoGroup::getClassTypeId())) continue;
    if (info.name.empty() && group->getName().getLength() > 0)
      info.name = group->getName().getString();
    for (int i = path->getIndex(depth + 1) - 1; i >= 0; --i) {
      SoNode* n = group->getChild(i);
      if (!got_tex && n->isOfType(SoTexture2::getClassTypeId())) {
        info.texture_ref = static_cast<SoTexture2*>(n)->filename.getValue().getString();
        got_tex = true;
      } else if (!got_mat && n->isOfType(SoMaterial::getClassTypeId())) {
        auto* m = static_cast<SoMaterial*>(n);
        if (m->diffuseColor.getNum() > 0) {
          const SbColor c = m->diffuseColor[0];
          info.color = {c[0], c[1], c[2]};
          info.has_color = true;
        }
        got_mat = true;
      }
    }
  }
  return info;
}

// Runs one node's reading; the first error stops the traversal and is kept in the collector.
template <typename Read>
SoCallbackAction::Response Guarded(void* data, Read&& read) {
  auto* c = static_cast<Collector*>(data);
  if (!c->status.ok()) return SoCallbackAction::ABORT;
  try {
    read(c);
  } catch (const StatusError& e) {
    c->status = e.status;
    return SoCallbackAction::ABORT;
  }
  return SoCallbackAction::CONTINUE;
}

SoCallbackAction::Response OnVrmlFaceSet(void* data, SoCallbackAction* action, const SoNode* node) {
  return Guarded(data, [&](Collector* c) {
    auto* ifs = const_cast<SoVRMLIndexedFaceSet*>(static_cast<const SoVRMLIndexedFaceSet*>(node));
    const auto* path = static_cast<const SoFullPath*>(action->getCurPath());
    ShapeInfo info = VrmlShapeInfo(path, ifs);
    info.texture_ref = c->OriginalReference(info.texture_ref);
    const std::string what = c->ShapeLabel(info);
    auto* coord = static_cast<SoVRMLCoordinate*>(ifs->coord.getValue());
    if (!coord || !coord->isOfType(SoVRMLCoordinate::getClassTypeId()) ||
        coord->point.getNum() == 0) {
      throw StatusError{Status::InputError(c->path + ": " + what + " has no Coordinate points")};
    }
    const int nv = coord->point.getNum();
    const SbVec3f* pts = coord->point.getValues(0);
    const int vbase = c->AddVertices(
        coord, action->getModelMatrix(), nv, [&](int i) { return pts[i]; }, what);
    int nuv = 0, uvbase = 0;
    auto* tc = static_cast<SoVRMLTextureCoordinate*>(ifs->texCoord.getValue());
    if (tc && tc->isOfType(SoVRMLTextureCoordinate::getClassTypeId()) && tc->point.getNum() > 0) {
      nuv = tc->point.getNum();
      const SbVec2f* uvs = tc->point.getValues(0);
      uvbase = c->AddUvs(
          tc, nuv, [&](int i) { return uvs[i]; }, what);
    }
    c->AddFaces(what, ifs->coordIndex.getValues(0), ifs->coordIndex.getNum(),
                ifs->texCoordIndex.getValues(0), ifs->texCoordIndex.getNum(), vbase, nv, uvbase,
                nuv, ifs->ccw.getValue(), info);
  });
}

SoCallbackAction::Response OnVrmlPointSet(void* data, SoCallbackAction* action,
                                          const SoNode* node) {
  return Guarded(data, [&](Collector* c) {
    auto* ps = static_cast<const SoVRMLPointSet*>(node);
    auto* coord = static_cast<SoVRMLCoordinate*>(ps->coord.getValue());
    if (!coord || !coord->isOfType(SoVRMLCoordinate::getClassTypeId())) return;
    const SbVec3f* pts = coord->point.getValues(0);
    c->AddVertices(
        coord, action->getModelMatrix(), coord->point.getNum(), [&](int i) { return pts[i]; },
        "PointSet");
  });
}

SoCallbackAction::Response OnInventorFaceSet(void* data, SoCallbackAction* action,
                                             const SoNode* node) {
  return Guarded(data, [&](Collector* c) {
    auto* ifs = static_cast<const SoIndexedFaceSet*>(node);
    const auto* path = static_cast<const SoFullPath*>(action->getCurPath());
    ShapeInfo info = InventorShapeInfo(path, const_cast<SoNode*>(node));
    info.texture_ref = c->OriginalReference(info.texture_ref);
    const std::string what = c->ShapeLabel(info);
    const int nv = action->getNumCoordinates();
    if (nv == 0) {
      throw StatusError{Status::InputError(c->path + ": " + what + " has no Coordinate3")};
    }
    const int vbase = c->AddVertices(
        &action->getCoordinate3(0), action->getModelMatrix(), nv,
        [&](int i) { return action->getCoordinate3(i); }, what);
    const int nuv = action->getNumTextureCoordinates();
    int uvbase = 0;
    if (nuv > 0) {
      uvbase = c->AddUvs(
          &action->getTextureCoordinate2(0), nuv,
          [&](int i) { return action->getTextureCoordinate2(i); }, what);
    }
    c->AddFaces(what, ifs->coordIndex.getValues(0), ifs->coordIndex.getNum(),
                ifs->textureCoordIndex.getValues(0), ifs->textureCoordIndex.getNum(), vbase, nv,
                uvbase, nuv, true, info);
  });
}

SoCallbackAction::Response CountNode(void* data, SoCallbackAction* action, const SoNode*) {
  auto* c = static_cast<Collector*>(data);
  if (!c->status.ok()) return SoCallbackAction::ABORT;
  // A node that USEs itself (or an ancestor) makes the graph a cycle: Coin would recurse until
  // the stack overflows. No acyclic file gets deeper than its nesting, which the pre-scan bounds.
  if (action->getCurPath()->getLength() > kMaxNesting) {
    c->status = Status::InputError(fmt::format(
        "{}: the scene graph is a cycle or deeper than {} nodes (a node USEd inside itself?)",
        c->path, kMaxNesting));
    return SoCallbackAction::ABORT;
  }
  if (++c->node_visits > kMaxNodeVisits) {
    c->status = Status::InputError(fmt::format(
        "{}: more than {} nodes to traverse (a DEF'd node USEd inside itself many times?)", c->path,
        kMaxNodeVisits));
    return SoCallbackAction::ABORT;
  }
  return SoCallbackAction::CONTINUE;
}

// The writers' unit node (kUnitNodeName: a top-level node of the file, or the first child of
// one) made neutral.
void NeutralizeUnitNode(SoSeparator* root) {
  auto neutralize = [](SoNode* node) {
    if (node->getName() != kUnitNodeName) return false;
    if (node->isOfType(SoVRMLTransform::getClassTypeId()))
      static_cast<SoVRMLTransform*>(node)->scale.setValue(1, 1, 1);
    else if (node->isOfType(SoUnits::getClassTypeId()))
      static_cast<SoUnits*>(node)->units.setValue(SoUnits::METERS);
    return true;
  };
  for (int i = 0; i < root->getNumChildren(); ++i) {
    SoNode* top = root->getChild(i);
    if (neutralize(top)) return;
    if (top->isOfType(SoGroup::getClassTypeId()) && static_cast<SoGroup*>(top)->getNumChildren() &&
        neutralize(static_cast<SoGroup*>(top)->getChild(0)))
      return;
  }
}

}  // namespace

Status ReadInventorOrVrml(const std::string& path, Mesh* mesh, const MeshReadOptions& options) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Status::InputError(path + ": no such file");
  if (fs::file_size(path, ec) == 0) return Status::InputError(path + ": file is empty");

  std::string text;
  std::map<std::string, std::string> original_of;
  if (Status s = PrescanText(path, &text, &original_of); !s.ok()) return s;

  std::lock_guard<std::mutex> lock(coin_mutex);
  static const bool initialized = [] {
    SoDB::init();
    SoVRMLImageTexture::setDelayFetchURL(TRUE);  // we load textures ourselves
    // Coin still opens Inventor Texture2 files while parsing, trying the name as given (in the
    // working folder) and in its directory list: it is handed absolute names (PrescanText) and
    // an empty list, so it opens nothing but the files the pre-scan checked.
    SoInput::clearDirectories();
    SoDebugError::setHandlerCallback(LogDebugError, nullptr);
    return true;
  }();
  (void)initialized;

  std::string read_errors;
  SoReadError::setHandlerCallback(CollectReadError, &read_errors);
  SoInput input;
  input.setBuffer(text.data(), text.size());  // the checked text, file references absolute
  if (!input.isValidFile()) {
    return Status::InputError(path + ": not a VRML97 or Open Inventor file (bad header)");
  }
  SoSeparator* root = SoDB::readAll(&input);
  input.closeFile();
  if (!root) {
    return Status::InputError(path + ": malformed: " +
                              (read_errors.empty() ? "parse error" : FirstReadError(read_errors)));
  }
  root->ref();
  NeutralizeUnitNode(root);
  Collector c;
  c.original_of = std::move(original_of);
  c.path = path;
  c.options = options;
  SoCallbackAction action;
  action.addPreCallback(SoNode::getClassTypeId(), CountNode, &c);
  action.addPreCallback(SoVRMLIndexedFaceSet::getClassTypeId(), OnVrmlFaceSet, &c);
  action.addPreCallback(SoVRMLPointSet::getClassTypeId(), OnVrmlPointSet, &c);
  action.addPreCallback(SoIndexedFaceSet::getClassTypeId(), OnInventorFaceSet, &c);
  action.apply(root);
  root->unref();
  if (!c.status.ok()) return c.status;
  if (c.V.empty()) return Status::InputError(path + ": contains no IndexedFaceSet or PointSet");

  Mesh& m = c.mesh;
  m.V.resize(c.V.size(), 3);
  for (size_t i = 0; i < c.V.size(); ++i) m.V.row(i) = c.V[i];
  m.F.resize(c.F.size(), 3);
  for (size_t i = 0; i < c.F.size(); ++i) m.F.row(i) = c.F[i];
  m.face_part = Eigen::Map<Eigen::VectorXi>(c.face_part.data(), c.face_part.size());
  if (c.any_uv) {
    // Faces of shapes without texture coordinates point at one extra (0,0) entry.
    const int none = static_cast<int>(c.UV.size());
    c.UV.emplace_back(0, 0);
    bool used_none = false;
    m.FUV.resize(c.FUV.size(), 3);
    for (size_t i = 0; i < c.FUV.size(); ++i) {
      Eigen::RowVector3i t = c.FUV[i];
      if (t[0] < 0) {
        t.setConstant(none);
        used_none = true;
      }
      m.FUV.row(i) = t;
    }
    if (!used_none) c.UV.pop_back();
    m.UV.resize(c.UV.size(), 2);
    for (size_t i = 0; i < c.UV.size(); ++i) m.UV.row(i) = c.UV[i];
  }
  if (options.merge_parts && m.parts.size() > 1) MergeParts(&m);
  EnsureParts(&m);
  Status s = ValidateMesh(m, path);
  if (!s.ok()) return s;
  *mesh = std::move(m);
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------------
// Writers.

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
// coordinates, then a Separator per part with its material and an IndexedFaceSet.
void AppendInventorScene(const Mesh& mesh, const TextureFiles& textures, fmt::memory_buffer& out) {
  const bool uv = mesh.has_uvs();
  fmt::format_to(
      std::back_inserter(out),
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

}  // namespace

// The VRML scene in metres: its millimetres under the unit node (kUnitNodeName).
void AppendVrmlSceneInMetres(const Mesh& mesh, const TextureFiles& textures,
                             fmt::memory_buffer& out) {
  fmt::format_to(std::back_inserter(out),
                 "DEF {} Transform {{\n  scale 0.001 0.001 0.001\n  children [\n", kUnitNodeName);
  AppendVrmlScene(mesh, textures, out);
  fmt::format_to(std::back_inserter(out), "  ]\n}}\n");
}

Status WriteVrml(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options) {
  return WriteSceneText(path, mesh, options, "#VRML V2.0 utf8", AppendVrmlSceneInMetres);
}

Status WriteInventor(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options) {
  return WriteSceneText(path, mesh, options, "#Inventor V2.1 ascii", AppendInventorScene);
}

}  // namespace headclone
