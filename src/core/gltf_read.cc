// glTF 2.0 binary (.glb) reading through tinygltf (private to gltf_read.cc and gltf_write.cc):
// the node graph's triangle primitives in the world frame, converted from the file's metres to
// millimetres, materials with embedded or external textures, morph targets' POSITION deltas
// (mesh.extras.targetNames; headclone computes normals itself) and animation clips of their
// weights. Any accessor may be sparse.
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>

#include "core/gltf_read_checks.h"
#include "core/mesh_io.h"
#include "core/texture_files.h"

namespace headclone {
namespace fs = std::filesystem;
using namespace gltf_detail;

namespace {

// Keeps encoded image bytes; headclone decodes them itself (through OpenImageIO).
bool KeepImageBytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                    const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

struct AccessorReader {
  const tinygltf::Model& model;
  std::string path;
  size_t max_elements;  // an accessor without a buffer view may claim any count: more than
                        // this is refused before any memory is taken

  // Reads accessor `index` as floats (normalized integers scaled to [0,1]); `comps` per element.
  std::vector<float> Floats(int index, int comps) const {
    const auto& acc = Get(index);
    const int ncomp = tinygltf::GetNumComponentsInType(acc.type);
    if (ncomp != comps) Fail("accessor " + std::to_string(index) + " has the wrong element type");
    std::vector<float> out;
    const int csize = tinygltf::GetComponentSizeInBytes(acc.componentType);
    ForEachElement(acc, index, [&](size_t i, const unsigned char* p) {
      if (out.empty()) out.assign(acc.count * comps, 0.f);  // the accessor checked by now
      for (int c = 0; c < comps; ++c) {
        const float v = Component(p + c * csize, acc.componentType, index);
        if (!std::isfinite(v))
          Fail("accessor " + std::to_string(index) + " contains NaN or infinite values");
        out[i * comps + c] = v;
      }
    });
    if (out.empty()) out.assign(acc.count * comps, 0.f);  // all zeros (count checked)
    return out;
  }

  std::vector<uint32_t> Indices(int index) const {
    const auto& acc = Get(index);
    if (acc.type != TINYGLTF_TYPE_SCALAR) Fail("index accessor is not scalar");
    std::vector<uint32_t> out;
    ForEachElement(acc, index, [&](size_t i, const unsigned char* p) {
      if (out.empty()) out.assign(acc.count, 0);
      out[i] = Integer(p, acc.componentType, "index accessor");
    });
    if (out.empty()) out.assign(acc.count, 0);  // all zeros (count checked)
    return out;
  }

  const tinygltf::Accessor& Get(int index) const {
    if (index < 0 || index >= static_cast<int>(model.accessors.size())) {
      Fail("accessor " + std::to_string(index) + " does not exist");
    }
    return model.accessors[index];
  }

  [[noreturn]] void Fail(const std::string& message) const {
    throw StatusError{Status::InputError(path + ": " + message)};
  }

 private:
  // f(element, its bytes) for every element the accessor stores: those of its buffer view (none
  // without one: the elements are zero, and an accessor with neither a buffer view nor sparse
  // substitutes is all zeros, as glTF allows), then the sparse substitutes, which replace theirs.
  // The accessor's count (without a buffer view) or its buffer view's bounds are checked before the
  // first call.
  template <class F>
  void ForEachElement(const tinygltf::Accessor& acc, int index, F&& f) const {
    const std::string what = "accessor " + std::to_string(index);
    if (acc.bufferView < 0 && acc.count > max_elements) {  // (a view's bytes bound the rest)
      Fail(what + " has " + std::to_string(acc.count) + " elements, more than a mesh may have (" +
           std::to_string(max_elements) + ")");
    }
    const int csize = tinygltf::GetComponentSizeInBytes(acc.componentType);
    const int ncomp = tinygltf::GetNumComponentsInType(acc.type);
    if (csize <= 0 || ncomp <= 0) Fail(what + " has an unknown component or element type");
    const size_t elem = static_cast<size_t>(csize) * static_cast<size_t>(ncomp);
    if (acc.bufferView >= 0) {
      if (acc.bufferView >= static_cast<int>(model.bufferViews.size()))
        Fail(what + " has no buffer view");
      const int s = acc.ByteStride(model.bufferViews[acc.bufferView]);
      if (s <= 0) Fail(what + " has an invalid stride");
      const unsigned char* base =
          ViewData(acc.bufferView, acc.byteOffset, acc.count, elem, static_cast<size_t>(s), what);
      for (size_t i = 0; i < acc.count; ++i) f(i, base + i * s);
    }
    if (!acc.sparse.isSparse) return;
    const auto& sp = acc.sparse;
    if (sp.count < 1 || static_cast<size_t>(sp.count) > acc.count)
      Fail(what + " has a sparse count outside 1.." + std::to_string(acc.count));
    const int isize = tinygltf::GetComponentSizeInBytes(sp.indices.componentType);
    if (isize <= 0 || sp.indices.byteOffset < 0 || sp.values.byteOffset < 0)
      Fail(what + " has invalid sparse indices or values");
    const unsigned char* idx = ViewData(sp.indices.bufferView, sp.indices.byteOffset, sp.count,
                                        isize, isize, what + "'s sparse indices");
    const unsigned char* values = ViewData(sp.values.bufferView, sp.values.byteOffset, sp.count,
                                           elem, elem, what + "'s sparse values");
    for (int k = 0; k < sp.count; ++k) {
      const uint32_t i =
          Integer(idx + k * isize, sp.indices.componentType, what + "'s sparse indices");
      if (i >= acc.count)
        Fail(what + ": sparse index " + std::to_string(i) + " out of range for " +
             std::to_string(acc.count) + " elements");
      f(i, values + k * elem);
    }
  }

  // The first byte of `count` elements of `elem` bytes, `stride` apart, at `offset` in buffer
  // view `view`; every bound checked without overflow (offsets and counts come from the file).
  const unsigned char* ViewData(int view_index, size_t offset, size_t count, size_t elem,
                                size_t stride, const std::string& what) const {
    if (view_index < 0 || view_index >= static_cast<int>(model.bufferViews.size()))
      Fail(what + " has no buffer view");
    const auto& view = model.bufferViews[view_index];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size()))
      Fail("buffer view " + std::to_string(view_index) + " has no buffer");
    const size_t size = model.buffers[view.buffer].data.size();
    bool inside = view.byteOffset <= size && view.byteLength <= size - view.byteOffset &&
                  offset <= view.byteLength;
    if (inside && count > 0) {
      inside = count - 1 <= (std::numeric_limits<size_t>::max() - elem) / stride &&
               (count - 1) * stride + elem <= view.byteLength - offset;
    }
    if (!inside) Fail(what + " reaches past the end of its buffer (truncated file?)");
    return model.buffers[view.buffer].data.data() + view.byteOffset + offset;
  }

  float Component(const unsigned char* p, int type, int index) const {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return *p / 255.f;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t u;
        std::memcpy(&u, p, 2);
        return u / 65535.f;
      }
      default:
        Fail("accessor " + std::to_string(index) + " has an unsupported component type");
    }
  }

  uint32_t Integer(const unsigned char* p, int type, const std::string& what) const {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return *p;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t u;
        std::memcpy(&u, p, 2);
        return u;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        uint32_t u;
        std::memcpy(&u, p, 4);
        return u;
      }
      default:
        Fail(what + " has an unsupported component type");
    }
  }
};

// glTF's numbers are metres, headclone's millimetres: the millimetres a file's unit is. A file
// an older headclone wrote (asset.generator "headclone...", no asset.extras.unit "m") is in
// millimetres; every other file follows the glTF specification.
double MillimetresPerUnit(const tinygltf::Asset& asset) {
  const bool metre_mark = asset.extras.IsObject() && asset.extras.Has(kUnitKey) &&
                          asset.extras.Get(kUnitKey).IsString() &&
                          asset.extras.Get(kUnitKey).Get<std::string>() == kMetre;
  const bool older_headclone = asset.generator.rfind("headclone", 0) == 0 && !metre_mark;
  return older_headclone ? 1.0 : 1.0 / kMetresPerMillimetre;
}

// glTF gives a vertex one texture coordinate, so writers split vertices along texture seams
// (WriteGlb does). Vertices that differ in nothing else (position, the file's normal, colour,
// morph offsets) become one again: the mesh gets its own topology back, and normals computed
// from it are continuous across the seams (no shading step there). UVs keep one row per glTF
// vertex, FUV the glTF indices.
void WeldTextureSeams(const std::vector<Eigen::RowVector3d>& normals, Mesh* mesh) {
  const int n = static_cast<int>(mesh->V.rows());
  std::map<std::vector<double>, int> first;
  std::vector<int> to(n);
  std::vector<int> kept;
  for (int v = 0; v < n; ++v) {
    std::vector<double> key;
    for (int c = 0; c < 3; ++c) key.push_back(mesh->V(v, c));
    if (static_cast<int>(normals.size()) == n)
      for (int c = 0; c < 3; ++c) key.push_back(normals[v][c]);
    if (mesh->C.rows() == n)
      for (int c = 0; c < 3; ++c) key.push_back(mesh->C(v, c));
    for (const MorphTarget& t : mesh->morph_targets)
      for (int c = 0; c < 3; ++c) key.push_back(t.dV(v, c));
    auto [it, added] = first.emplace(std::move(key), static_cast<int>(kept.size()));
    if (added) kept.push_back(v);
    to[v] = it->second;
  }
  if (static_cast<int>(kept.size()) == n) return;
  for (int f = 0; f < mesh->F.rows(); ++f)
    for (int c = 0; c < 3; ++c) mesh->F(f, c) = to[mesh->F(f, c)];
  auto rows = [&](const auto& M) {
    std::decay_t<decltype(M)> out(kept.size(), M.cols());
    for (size_t i = 0; i < kept.size(); ++i) out.row(i) = M.row(kept[i]);
    return out;
  };
  mesh->V = rows(mesh->V);
  if (mesh->C.rows() == n) mesh->C = rows(mesh->C);
  for (MorphTarget& t : mesh->morph_targets) t.dV = rows(t.dV);
  mesh->N.resize(0, 3);
}

Eigen::Matrix4d NodeMatrix(const tinygltf::Node& n) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (n.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = n.matrix[c * 4 + r];
    return m;
  }
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3)
    a.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4) {
    a.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2])
                 .normalized());
  }
  if (n.scale.size() == 3) a.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
  return a.matrix();
}

// ReadGlb's state while it walks the model: the vertices, faces and parts gathered so far.
struct GlbReader {
  const tinygltf::Model& model;
  const std::string& path;
  const MeshReadOptions& options;
  AccessorReader reader;
  Mesh mesh;
  std::map<int, int> material_of;
  std::vector<Eigen::RowVector3d> V, Nrm;  // Nrm: as the file gives them (for welding)
  std::vector<Eigen::RowVector2d> UV;
  std::vector<Eigen::RowVector3f> C;
  std::vector<Eigen::RowVector3i> F;
  std::vector<int> face_part;
  bool any_uv = false, all_color = true;
  // (position accessor, the node's world matrix) -> vertex offset: the primitives of a mesh, and
  // the meshes of nodes in one frame (headclone's part meshes), that share a POSITION accessor
  // share their vertices; an instance elsewhere gets its own.
  std::map<std::pair<int, std::vector<double>>, int> block;
  int targets_mesh = -1, targets_offset = 0, targets_count = 0, targets_pos_acc = -1;
  std::vector<char> reached;
  std::vector<std::pair<int, Eigen::Matrix4d>> pending;
  const double mm_per_unit;  // lengths in the file to headclone's millimetres

  GlbReader(const tinygltf::Model& m, const std::string& p, const MeshReadOptions& o)
      : model(m),
        path(p),
        options(o),
        reader{m, p, static_cast<size_t>(std::max<int64_t>(o.max_vertices, 3 * o.max_faces))},
        mm_per_unit(MillimetresPerUnit(m.asset)) {}

  // The mesh material of glTF material `gm` (-1: none), added the first time it is used.
  int MaterialFor(int gm) {
    if (gm < 0 || gm >= static_cast<int>(model.materials.size())) return -1;
    auto it = material_of.find(gm);
    if (it != material_of.end()) return it->second;
    const auto& src = model.materials[gm];
    Material m;
    m.name = src.name.empty() ? "material" + std::to_string(gm) : src.name;
    const auto& f = src.pbrMetallicRoughness.baseColorFactor;
    if (f.size() >= 3) m.base_color = Eigen::Vector3f(f[0], f[1], f[2]);
    const int ti = src.pbrMetallicRoughness.baseColorTexture.index;
    if (ti >= 0 && ti < static_cast<int>(model.textures.size())) {
      const int ii = model.textures[ti].source;
      if (ii < 0 || ii >= static_cast<int>(model.images.size()))
        reader.Fail("texture without image");
      const auto& img = model.images[ii];
      m.texture_name = img.uri.empty() ? m.name + (img.mimeType == "image/jpeg" ? ".jpg" : ".png")
                                       : fs::path(img.uri).filename().string();
      if (options.load_textures) {
        std::vector<uint8_t> bytes(img.image.begin(), img.image.end());
        Status s = DecodeImage(bytes, path + " (image " + std::to_string(ii) + ")", &m.texture,
                               options.image);
        if (!s.ok()) throw StatusError{s};
      }
    }
    mesh.materials.push_back(std::move(m));
    return material_of[gm] = static_cast<int>(mesh.materials.size()) - 1;
  }

  // The vertices of primitive `prim` of node `node` (POSITION in the world frame M, NORMAL,
  // TEXCOORD_0, COLOR_0), once per (position accessor, world frame); returns their offset.
  int AddVertexBlock(const tinygltf::Node& node, const tinygltf::Primitive& prim, int pos_acc,
                     int nv, const Eigen::Matrix4d& M) {
    auto key = std::make_pair(pos_acc, std::vector<double>(M.data(), M.data() + 16));
    if (auto it = block.find(key); it != block.end()) return it->second;
    const int base = static_cast<int>(V.size());
    block[key] = base;
    const auto p = reader.Floats(pos_acc, 3);
    for (int i = 0; i < nv; ++i) {
      const Eigen::Vector4d q = M * Eigen::Vector4d(p[i * 3], p[i * 3 + 1], p[i * 3 + 2], 1);
      V.emplace_back(q.x() * mm_per_unit, q.y() * mm_per_unit, q.z() * mm_per_unit);
      CheckMeshSize(path, V.size(), F.size(), options);
    }
    if (auto n = prim.attributes.find("NORMAL"); n != prim.attributes.end()) {
      const auto nr = reader.Floats(n->second, 3);
      if (nr.size() != static_cast<size_t>(nv) * 3)
        reader.Fail("NORMAL count differs from POSITION");
      Nrm.resize(base, Eigen::RowVector3d::Zero());
      for (int i = 0; i < nv; ++i) Nrm.emplace_back(nr[i * 3], nr[i * 3 + 1], nr[i * 3 + 2]);
    }
    Nrm.resize(V.size(), Eigen::RowVector3d::Zero());
    if (auto t = prim.attributes.find("TEXCOORD_0"); t != prim.attributes.end()) {
      const auto uv = reader.Floats(t->second, 2);
      if (uv.size() != static_cast<size_t>(nv) * 2)
        reader.Fail("TEXCOORD_0 count differs from POSITION");
      UV.resize(base);
      for (int i = 0; i < nv; ++i) UV.emplace_back(uv[i * 2], 1.0 - uv[i * 2 + 1]);
      any_uv = true;
    }
    UV.resize(V.size(), Eigen::RowVector2d(0, 0));
    if (auto c = prim.attributes.find("COLOR_0"); c != prim.attributes.end()) {
      const auto& acc = reader.Get(c->second);
      const int comps = tinygltf::GetNumComponentsInType(acc.type);
      if (comps != 3 && comps != 4) reader.Fail("COLOR_0 is neither VEC3 nor VEC4");
      const auto col = reader.Floats(c->second, comps);
      if (col.size() != static_cast<size_t>(nv) * comps)
        reader.Fail("COLOR_0 count differs from POSITION");
      C.resize(base);
      for (int i = 0; i < nv; ++i)
        C.emplace_back(col[i * comps], col[i * comps + 1], col[i * comps + 2]);
    } else {
      all_color = false;
    }
    if (!prim.targets.empty() && targets_mesh < 0) {
      targets_mesh = node.mesh;
      targets_offset = base;
      targets_count = nv;
      targets_pos_acc = pos_acc;
    }
    return base;
  }

  // One triangle primitive (primitive `pi` of the node's mesh `gm`): its vertices, one part
  // and the part's faces. The part is named by the primitive's extras.part (headclone before
  // part meshes), else by its mesh (and its index when the mesh has several primitives).
  void AddPrimitive(const tinygltf::Node& node, const tinygltf::Mesh& gm, size_t pi,
                    const Eigen::Matrix4d& M) {
    const auto& prim = gm.primitives[pi];
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) return;
    auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) reader.Fail("primitive without POSITION");
    const int nv = static_cast<int>(reader.Get(pos_it->second).count);
    const int base = AddVertexBlock(node, prim, pos_it->second, nv, M);
    std::vector<uint32_t> idx;
    if (prim.indices >= 0) {
      idx = reader.Indices(prim.indices);
    } else {
      idx.resize(nv);
      for (int i = 0; i < nv; ++i) idx[i] = i;
    }
    if (idx.size() % 3) reader.Fail("triangle index count is not a multiple of 3");
    const int part = static_cast<int>(mesh.parts.size());
    std::string pname = gm.name.empty() ? "mesh" + std::to_string(node.mesh) : gm.name;
    if (prim.extras.IsObject() && prim.extras.Has("part") && prim.extras.Get("part").IsString()) {
      pname = prim.extras.Get("part").Get<std::string>();
    } else if (gm.primitives.size() > 1) {
      pname += "_" + std::to_string(pi);
    }
    mesh.parts.push_back({pname, MaterialFor(prim.material)});
    for (size_t k = 0; k < idx.size(); k += 3) {
      for (int j = 0; j < 3; ++j) {
        if (idx[k + j] >= static_cast<uint32_t>(nv)) {
          reader.Fail("triangle index " + std::to_string(idx[k + j]) + " out of range for " +
                      std::to_string(nv) + " vertices");
        }
      }
      F.emplace_back(base + idx[k], base + idx[k + 1], base + idx[k + 2]);
      CheckMeshSize(path, V.size(), F.size(), options);
      face_part.push_back(part);
    }
  }

  // One node's meshes, in the world frame M.
  void AddNode(int ni, const Eigen::Matrix4d& M) {
    const auto& node = model.nodes[ni];
    if (node.mesh >= 0) {
      if (node.mesh >= static_cast<int>(model.meshes.size()))
        reader.Fail("mesh index out of range");
      const auto& gm = model.meshes[node.mesh];
      for (size_t pi = 0; pi < gm.primitives.size(); ++pi) AddPrimitive(node, gm, pi, M);
    }
  }

  // The node hierarchy, depth first in the file's order, without recursion (a chain of
  // nodes may be as long as the file allows). glTF's hierarchy is a forest: a node reached
  // a second time (two parents, a cycle, a root listed twice) is refused, so every node is
  // read once and a file cannot make the walk exponential.
  void Walk(int root) {
    pending.emplace_back(root, Eigen::Matrix4d::Identity());
    while (!pending.empty()) {
      const auto [ni, parent] = pending.back();
      pending.pop_back();
      if (ni < 0 || ni >= static_cast<int>(model.nodes.size()))
        reader.Fail("node index " + std::to_string(ni) + " out of range");
      if (reached[ni]) {
        reader.Fail("node " + std::to_string(ni) +
                    " is reached twice (a node with two parents or a cycle; glTF's node "
                    "hierarchy must be a tree)");
      }
      reached[ni] = 1;
      const auto& node = model.nodes[ni];
      const Eigen::Matrix4d M = parent * NodeMatrix(node);
      AddNode(ni, M);
      for (auto c = node.children.rbegin(); c != node.children.rend(); ++c)
        pending.emplace_back(*c, M);
    }
  }

  // The default scene's nodes, or without scenes every node that is nobody's child.
  void WalkScene() {
    reached.assign(model.nodes.size(), 0);
    const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (model.scenes.empty()) {  // every node that is nobody's child is a root
      std::vector<char> is_child(model.nodes.size(), 0);
      for (const auto& n : model.nodes)
        for (int c : n.children)
          if (c >= 0 && c < static_cast<int>(model.nodes.size())) is_child[c] = 1;
      for (size_t i = 0; i < model.nodes.size(); ++i)
        if (!is_child[i]) Walk(static_cast<int>(i));
      for (size_t i = 0; i < model.nodes.size(); ++i)
        if (!reached[i]) reader.Fail("node " + std::to_string(i) + " is in a cycle");
    } else {
      if (scene >= static_cast<int>(model.scenes.size()))
        reader.Fail("default scene does not exist");
      for (int ni : model.scenes[scene].nodes) Walk(ni);
    }
    if (V.empty()) reader.Fail("contains no triangle mesh");
  }

  // The gathered vertices, faces, texture coordinates and colours into `mesh`.
  void Assemble() {
    mesh.V.resize(V.size(), 3);
    for (size_t i = 0; i < V.size(); ++i) mesh.V.row(i) = V[i];
    mesh.F.resize(F.size(), 3);
    for (size_t i = 0; i < F.size(); ++i) mesh.F.row(i) = F[i];
    mesh.face_part = Eigen::Map<Eigen::VectorXi>(face_part.data(), face_part.size());
    if (any_uv) {
      mesh.UV.resize(UV.size(), 2);
      for (size_t i = 0; i < UV.size(); ++i) mesh.UV.row(i) = UV[i];
      mesh.FUV = mesh.F;
    }
    if (all_color && C.size() == V.size()) {
      mesh.C.resize(C.size(), 3);
      for (size_t i = 0; i < C.size(); ++i) mesh.C.row(i) = C[i];
    }
  }

  // Morph targets and their weight animations (for the one mesh that has targets).
  void ReadMorphTargets() {
    if (targets_mesh < 0) return;
    const auto& gm = model.meshes[targets_mesh];
    const auto& prim0 =
        *std::find_if(gm.primitives.begin(), gm.primitives.end(), [&](const auto& p) {
          auto it = p.attributes.find("POSITION");
          return it != p.attributes.end() && it->second == targets_pos_acc && !p.targets.empty();
        });
    std::vector<std::string> names;
    if (gm.extras.IsObject() && gm.extras.Has("targetNames") &&
        gm.extras.Get("targetNames").IsArray()) {
      const auto& arr = gm.extras.Get("targetNames");
      for (size_t i = 0; i < arr.ArrayLen(); ++i)
        names.push_back(arr.Get(static_cast<int>(i)).IsString()
                            ? arr.Get(static_cast<int>(i)).Get<std::string>()
                            : "");
    }
    for (size_t t = 0; t < prim0.targets.size(); ++t) {
      MorphTarget target;
      target.name = t < names.size() && !names[t].empty() ? names[t] : "target" + std::to_string(t);
      target.dV = Eigen::MatrixXd::Zero(mesh.V.rows(), 3);
      auto it = prim0.targets[t].find("POSITION");
      if (it != prim0.targets[t].end()) {
        const auto d = reader.Floats(it->second, 3);
        if (d.size() != static_cast<size_t>(targets_count) * 3)
          reader.Fail("morph target size differs from POSITION");
        for (int i = 0; i < targets_count; ++i)
          for (int c = 0; c < 3; ++c) target.dV(targets_offset + i, c) = d[i * 3 + c] * mm_per_unit;
      }
      mesh.morph_targets.push_back(std::move(target));
    }
    ReadAnimations();
  }

  // The animations' weight channels (the first of each animation), one clip each.
  void ReadAnimations() {
    for (const auto& ga : model.animations) {
      for (const auto& ch : ga.channels) {
        if (ch.target_path != "weights") continue;
        if (ch.sampler < 0 || ch.sampler >= static_cast<int>(ga.samplers.size()))
          reader.Fail("animation channel without sampler");
        const auto& smp = ga.samplers[ch.sampler];
        const auto times = reader.Floats(smp.input, 1);
        const auto w = reader.Floats(smp.output, 1);
        const size_t nt = mesh.morph_targets.size();
        if (w.size() != times.size() * nt)
          reader.Fail("animation '" + ga.name + "' output size does not match its targets");
        MorphAnimation anim;
        anim.name = ga.name;
        anim.times.resize(times.size());
        anim.weights.resize(times.size(), nt);
        for (size_t k = 0; k < times.size(); ++k) {
          anim.times[k] = times[k];
          for (size_t t = 0; t < nt; ++t) anim.weights(k, t) = w[k * nt + t];
        }
        mesh.animations.push_back(std::move(anim));
        break;
      }
    }
  }
};

// The .glb at `path` parsed by tinygltf, after CheckGlbJson and with external files confined
// to the model's folder.
Status LoadModel(const std::string& path, tinygltf::Model* model) {
  std::string bytes;
  Status s = ReadWholeFile(path, kMaxGlbBytes, "a .glb", &bytes);
  if (!s.ok()) return s;
  if (bytes.empty()) return Status::InputError(path + ": file is empty");
  s = CheckGlbJson(path, bytes);
  if (!s.ok()) return s;

  GlbFolder folder;
  folder.base = fs::path(path).parent_path().string();
  if (folder.base.empty()) folder.base = ".";
  tinygltf::FsCallbacks callbacks{ConfinedFileExists, KeepFilePath, ConfinedReadWholeFile,
                                  RefuseWriteWholeFile, &folder};
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks(callbacks);
  loader.SetImageLoader(KeepImageBytes, nullptr);
  std::string err, warn;
  if (!loader.LoadBinaryFromMemory(model, &err, &warn,
                                   reinterpret_cast<const unsigned char*>(bytes.data()),
                                   static_cast<unsigned int>(bytes.size()), folder.base)) {
    if (!folder.refused.empty()) return Status::InputError(path + ": " + folder.refused);
    return Status::InputError(path + ": not a valid glTF binary: " + (err.empty() ? warn : err));
  }
  return Status::Ok();
}

}  // namespace

Status ReadGlb(const std::string& path, Mesh* out, const MeshReadOptions& options) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Status::InputError(path + ": no such file");
  tinygltf::Model model;
  Status s = LoadModel(path, &model);
  if (!s.ok()) return s;
  Mesh mesh;
  try {
    GlbReader glb(model, path, options);
    glb.WalkScene();
    glb.Assemble();
    glb.ReadMorphTargets();
    WeldTextureSeams(glb.Nrm, &glb.mesh);
    mesh = std::move(glb.mesh);
  } catch (const StatusError& e) {
    return e.status;
  }
  if (options.merge_parts && mesh.parts.size() > 1) MergeParts(&mesh);
  EnsureParts(&mesh);
  s = ValidateMesh(mesh, path);
  if (!s.ok()) return s;
  *out = std::move(mesh);
  return Status::Ok();
}

}  // namespace headclone
