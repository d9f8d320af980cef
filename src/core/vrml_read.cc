// VRML97 and Open Inventor reading through Coin3D (the only file that includes it): the text
// checked first (vrml_prescan.cc), parsed by Coin, its scene walked with an SoCallbackAction that
// collects every IndexedFaceSet and PointSet with its transform. vrml_write.cc writes both formats.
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

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "core/mesh_io.h"
#include "core/texture_files.h"
#include "core/vrml_prescan.h"

namespace headclone {
namespace fs = std::filesystem;

namespace {

std::mutex coin_mutex;  // Coin's database and error handlers are process-global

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

  // Where the polygons of one face set go: its first vertex and texture coordinate, how its
  // texture coordinates are indexed, its winding and its part.
  struct FaceSetTarget {
    int vbase, uvbase;
    bool indexed_uv, per_vertex_uv, ccw;
    int part;
  };

  // Triangulates face `face_no` of a face set (its corners `poly`, their texture coordinates
  // `tpoly` when indexed) into F, FUV and face_part; a face of one or two corners is skipped.
  void AddPolygon(const FaceSetTarget& to, const std::string& what, int face_no,
                  const std::vector<int>& poly, const std::vector<int>& tpoly) {
    if (poly.size() >= 3) {
      Eigen::MatrixXd PV(poly.size(), 3);
      for (size_t k = 0; k < poly.size(); ++k) PV.row(k) = V[to.vbase + poly[k]];
      std::vector<int> local(poly.size());
      for (size_t k = 0; k < poly.size(); ++k) local[k] = static_cast<int>(k);
      for (auto t : TriangulatePolygon(PV, local)) {
        if (!to.ccw) std::swap(t[1], t[2]);
        F.emplace_back(to.vbase + poly[t[0]], to.vbase + poly[t[1]], to.vbase + poly[t[2]]);
        CheckMeshSize(path, V.size(), F.size(), options);
        if (to.indexed_uv || to.per_vertex_uv) {
          const std::vector<int>& tp = to.indexed_uv ? tpoly : poly;
          FUV.emplace_back(to.uvbase + tp[t[0]], to.uvbase + tp[t[1]], to.uvbase + tp[t[2]]);
        } else {
          FUV.emplace_back(-1, -1, -1);
        }
        face_part.push_back(to.part);
      }
    } else if (!poly.empty()) {
      spdlog::warn("{}: {}: face {} has fewer than 3 vertices; skipped", path, what, face_no);
    }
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
    const FaceSetTarget to{vbase, uvbase, indexed_uv, per_vertex_uv, ccw, part};
    std::vector<int> poly, tpoly;
    int face_no = 0;
    auto flush = [&]() {
      AddPolygon(to, what, face_no, poly, tpoly);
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

// ------------------------------------------------------------------ the scene Coin parsed

// Nodes one traversal may visit: DEF/USE can make a small file a graph with exponentially many
// paths; a scan's file has a few hundred nodes.
constexpr long kMaxNodeVisits = 2'000'000;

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
  if (action->getCurPath()->getLength() > kMaxVrmlNesting) {
    c->status = Status::InputError(fmt::format(
        "{}: the scene graph is a cycle or deeper than {} nodes (a node USEd inside itself?)",
        c->path, kMaxVrmlNesting));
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

// Coin's one-time setup (under coin_mutex).
void InitializeCoin() {
  static const bool initialized = [] {
    SoDB::init();
    SoVRMLImageTexture::setDelayFetchURL(TRUE);  // we load textures ourselves
    // Coin still opens Inventor Texture2 files while parsing, trying the name as given (in the
    // working folder) and in its directory list: it is handed absolute names (PrescanVrmlText)
    // and an empty list, so it opens nothing but the files the pre-scan checked.
    SoInput::clearDirectories();
    SoDebugError::setHandlerCallback(LogDebugError, nullptr);
    return true;
  }();
  (void)initialized;
}

// Coin's parse of the checked `text` of `path` (under coin_mutex): `*root` is the scene, not yet
// referenced. Coin's read errors collect in `*read_errors`, which must outlive the traversal.
Status ParseWithCoin(const std::string& path, const std::string& text, std::string* read_errors,
                     SoSeparator** root) {
  SoReadError::setHandlerCallback(CollectReadError, read_errors);
  SoInput input;
  input.setBuffer(text.data(), text.size());  // the checked text, file references absolute
  if (!input.isValidFile()) {
    return Status::InputError(path + ": not a VRML97 or Open Inventor file (bad header)");
  }
  *root = SoDB::readAll(&input);
  input.closeFile();
  if (!*root) {
    return Status::InputError(
        path +
        ": malformed: " + (read_errors->empty() ? "parse error" : FirstReadError(*read_errors)));
  }
  return Status::Ok();
}

// Walks the scene from `root` into the collector (its status holds the first error).
void Collect(SoSeparator* root, Collector* c) {
  root->ref();
  NeutralizeUnitNode(root);
  SoCallbackAction action;
  action.addPreCallback(SoNode::getClassTypeId(), CountNode, c);
  action.addPreCallback(SoVRMLIndexedFaceSet::getClassTypeId(), OnVrmlFaceSet, c);
  action.addPreCallback(SoVRMLPointSet::getClassTypeId(), OnVrmlPointSet, c);
  action.addPreCallback(SoIndexedFaceSet::getClassTypeId(), OnInventorFaceSet, c);
  action.apply(root);
  root->unref();
}

// The collector's mesh with the vertices, faces and texture coordinates it gathered.
Mesh CollectedMesh(Collector* c) {
  Mesh& m = c->mesh;
  m.V.resize(c->V.size(), 3);
  for (size_t i = 0; i < c->V.size(); ++i) m.V.row(i) = c->V[i];
  m.F.resize(c->F.size(), 3);
  for (size_t i = 0; i < c->F.size(); ++i) m.F.row(i) = c->F[i];
  m.face_part = Eigen::Map<Eigen::VectorXi>(c->face_part.data(), c->face_part.size());
  if (c->any_uv) {
    // Faces of shapes without texture coordinates point at one extra (0,0) entry.
    const int none = static_cast<int>(c->UV.size());
    c->UV.emplace_back(0, 0);
    bool used_none = false;
    m.FUV.resize(c->FUV.size(), 3);
    for (size_t i = 0; i < c->FUV.size(); ++i) {
      Eigen::RowVector3i t = c->FUV[i];
      if (t[0] < 0) {
        t.setConstant(none);
        used_none = true;
      }
      m.FUV.row(i) = t;
    }
    if (!used_none) c->UV.pop_back();
    m.UV.resize(c->UV.size(), 2);
    for (size_t i = 0; i < c->UV.size(); ++i) m.UV.row(i) = c->UV[i];
  }
  return std::move(m);
}

}  // namespace

Status ReadInventorOrVrml(const std::string& path, Mesh* mesh, const MeshReadOptions& options) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Status::InputError(path + ": no such file");
  if (fs::file_size(path, ec) == 0) return Status::InputError(path + ": file is empty");

  std::string text;
  std::map<std::string, std::string> original_of;
  if (Status s = PrescanVrmlText(path, &text, &original_of); !s.ok()) return s;

  std::lock_guard<std::mutex> lock(coin_mutex);
  InitializeCoin();
  std::string read_errors;
  SoSeparator* root = nullptr;
  if (Status s = ParseWithCoin(path, text, &read_errors, &root); !s.ok()) return s;
  Collector c;
  c.original_of = std::move(original_of);
  c.path = path;
  c.options = options;
  Collect(root, &c);
  if (!c.status.ok()) return c.status;
  if (c.V.empty()) return Status::InputError(path + ": contains no IndexedFaceSet or PointSet");

  Mesh m = CollectedMesh(&c);
  if (options.merge_parts && m.parts.size() > 1) MergeParts(&m);
  EnsureParts(&m);
  Status s = ValidateMesh(m, path);
  if (!s.ok()) return s;
  *mesh = std::move(m);
  return Status::Ok();
}

}  // namespace headclone
