// glTF 2.0 binary (.glb) writing through tinygltf (private to gltf_write.cc and gltf_read.cc):
// a mesh and a node per part, named as the part, under one "head" node, in metres (glTF's unit;
// asset.extras.unit "m"), embedded textures, named morph targets (mesh.extras.targetNames) as
// sparse POSITION and NORMAL deltas, and animation clips of their weights. glTF's JSON is UTF-8:
// a name's bytes that are not UTF-8 are read as Latin-1 (docs/formats.md).
#include <tiny_gltf.h>

#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/gltf_read_checks.h"
#include "core/mesh_io.h"
#include "core/texture_files.h"

namespace headclone {

namespace {

// `name` as UTF-8: its valid UTF-8 sequences as they are, every other byte read as Latin-1
// (U+0080..U+00FF), the 8-bit encoding an OBJ or VRML file's names most often are in. glTF's
// JSON must be UTF-8 (the serializer refuses anything else).
std::string Utf8Name(const std::string& name) {
  std::string out;
  const auto* s = reinterpret_cast<const unsigned char*>(name.data());
  const size_t n = name.size();
  for (size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    // The length of a valid sequence starting here (0: none), with the second byte's range.
    size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c < 0x80)
      len = 1;
    else if (c >= 0xC2 && c <= 0xDF)
      len = 2;
    else if (c >= 0xE0 && c <= 0xEF)
      len = 3, lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    else if (c >= 0xF0 && c <= 0xF4)
      len = 4, lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    bool valid = len > 0 && i + len <= n;
    for (size_t k = 1; valid && k < len; ++k) {
      const unsigned char b = s[i + k];
      valid = k == 1 ? b >= lo && b <= hi : b >= 0x80 && b <= 0xBF;
    }
    if (valid) {
      out.append(name, i, len);
      i += len;
    } else {  // Latin-1: U+0080..U+00FF in two bytes
      out.push_back(static_cast<char>(0xC0 | (c >> 6)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
      ++i;
    }
  }
  return out;
}

class BinBuilder {
 public:
  explicit BinBuilder(tinygltf::Model* model) : model_(model) {}

  int AddView(const void* data, size_t bytes, int target) {
    while (bin_.size() % 4) bin_.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = bin_.size();
    view.byteLength = bytes;
    if (target) view.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    bin_.insert(bin_.end(), p, p + bytes);
    model_->bufferViews.push_back(view);
    return static_cast<int>(model_->bufferViews.size()) - 1;
  }

  // Adds a float accessor of `type` (VEC3, VEC2, SCALAR) with min/max filled in.
  int AddFloats(const std::vector<float>& values, int type, int comps, int target, bool minmax) {
    tinygltf::Accessor acc;
    acc.bufferView = AddView(values.data(), values.size() * sizeof(float), target);
    acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    acc.type = type;
    acc.count = values.size() / comps;
    if (minmax && acc.count > 0) {
      acc.minValues.assign(comps, 1e300);
      acc.maxValues.assign(comps, -1e300);
      for (size_t i = 0; i < acc.count; ++i) {
        for (int c = 0; c < comps; ++c) {
          acc.minValues[c] = std::min<double>(acc.minValues[c], values[i * comps + c]);
          acc.maxValues[c] = std::max<double>(acc.maxValues[c], values[i * comps + c]);
        }
      }
    }
    model_->accessors.push_back(acc);
    return static_cast<int>(model_->accessors.size()) - 1;
  }

  // Triangle indices into `vertices` glTF vertices: 16-bit when they fit (glTF reserves the
  // largest value of the type for primitive restart), 32-bit otherwise.
  int AddIndices(const std::vector<uint32_t>& idx, size_t vertices) {
    tinygltf::Accessor acc;
    acc.bufferView = AddIndexView(idx, vertices < 65536, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER,
                                  &acc.componentType);
    acc.type = TINYGLTF_TYPE_SCALAR;
    acc.count = idx.size();
    model_->accessors.push_back(acc);
    return static_cast<int>(model_->accessors.size()) - 1;
  }

  // A VEC3 float accessor of `count` elements, zero but at `rows` (increasing), which hold
  // `values` (3 a row): a sparse accessor without a buffer view (none at all when `rows` is
  // empty), its min/max over every element.
  int AddSparseVec3(size_t count, const std::vector<uint32_t>& rows,
                    const std::vector<float>& values) {
    tinygltf::Accessor acc;
    acc.bufferView = -1;
    acc.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    acc.type = TINYGLTF_TYPE_VEC3;
    acc.count = count;
    const bool zeros = rows.size() < count;
    acc.minValues.assign(3, zeros ? 0.0 : 1e300);
    acc.maxValues.assign(3, zeros ? 0.0 : -1e300);
    for (size_t i = 0; i < values.size(); ++i) {
      acc.minValues[i % 3] = std::min<double>(acc.minValues[i % 3], values[i]);
      acc.maxValues[i % 3] = std::max<double>(acc.maxValues[i % 3], values[i]);
    }
    if (!rows.empty()) {
      acc.sparse.isSparse = true;
      acc.sparse.count = static_cast<int>(rows.size());
      acc.sparse.indices.bufferView =
          AddIndexView(rows, count <= 65536, 0, &acc.sparse.indices.componentType);
      acc.sparse.indices.byteOffset = 0;
      acc.sparse.values.bufferView = AddView(values.data(), values.size() * sizeof(float), 0);
      acc.sparse.values.byteOffset = 0;
    }
    model_->accessors.push_back(acc);
    return static_cast<int>(model_->accessors.size()) - 1;
  }

  // `idx` as 16-bit (`shorts`) or 32-bit integers in a view of `target`; `type` gets their type.
  int AddIndexView(const std::vector<uint32_t>& idx, bool shorts, int target, int* type) {
    *type = shorts ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    if (!shorts) return AddView(idx.data(), idx.size() * 4, target);
    const std::vector<uint16_t> narrow(idx.begin(), idx.end());
    return AddView(narrow.data(), narrow.size() * 2, target);
  }

  void Finish() {
    while (bin_.size() % 4) bin_.push_back(0);
    tinygltf::Buffer buffer;
    buffer.data = std::move(bin_);
    model_->buffers.push_back(std::move(buffer));
  }

 private:
  tinygltf::Model* model_;
  std::vector<unsigned char> bin_;
};

// glTF has one index per corner: the glTF vertices (a mesh vertex and its texture coordinate)
// and the faces over them.
struct GlbVertices {
  std::vector<int> gv_vertex, gv_uv;
  Eigen::MatrixXi GF;
};

GlbVertices SplitUvCorners(const Mesh& mesh, bool uv) {
  GlbVertices g;
  std::vector<int>& gv_vertex = g.gv_vertex;
  std::vector<int>& gv_uv = g.gv_uv;
  Eigen::MatrixXi& GF = g.GF;
  GF.resize(mesh.F.rows(), 3);
  if (uv) {
    std::vector<std::map<int, int>> seen(mesh.V.rows());
    for (int f = 0; f < mesh.F.rows(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.F(f, k), t = mesh.FUV(f, k);
        auto [it, inserted] = seen[v].emplace(t, static_cast<int>(gv_vertex.size()));
        if (inserted) {
          gv_vertex.push_back(v);
          gv_uv.push_back(t);
        }
        GF(f, k) = it->second;
      }
    }
    // Vertices no face uses are kept too (the reader then returns the same vertex count).
    for (int v = 0; v < mesh.V.rows(); ++v) {
      if (seen[v].empty()) {
        gv_vertex.push_back(v);
        gv_uv.push_back(-1);
      }
    }
  } else {
    gv_vertex.resize(mesh.V.rows());
    for (int v = 0; v < mesh.V.rows(); ++v) gv_vertex[v] = v;
    GF = mesh.F;
  }
  return g;
}

// The vertex attributes' accessors (-1: none) and the POSITION and NORMAL accessors of each
// morph target.
struct GlbAttributes {
  int pos_acc = -1, nrm_acc = -1, tex_acc = -1, col_acc = -1;
  std::vector<std::pair<int, int>> target_acc;
};

// `deltas` (rows of glTF vertex `gv_vertex[i]`, times `scale`) as a sparse VEC3 accessor of the
// glTF vertices whose delta is not zero in float.
int AddSparseDeltas(const Eigen::MatrixXd& deltas, double scale, const std::vector<int>& gv_vertex,
                    BinBuilder& bin) {
  std::vector<uint32_t> rows;
  std::vector<float> values;
  for (size_t i = 0; i < gv_vertex.size(); ++i) {
    float d[3];
    for (int c = 0; c < 3; ++c) d[c] = static_cast<float>(deltas(gv_vertex[i], c) * scale);
    if (d[0] == 0.f && d[1] == 0.f && d[2] == 0.f) continue;
    rows.push_back(static_cast<uint32_t>(i));
    values.insert(values.end(), d, d + 3);
  }
  return bin.AddSparseVec3(gv_vertex.size(), rows, values);
}

// Each morph target's POSITION deltas (in metres) and NORMAL deltas: the change of the
// computed vertex normals when the target is applied whole, so that shading follows the shape.
// Both sparse: a target moves a few hundred of the head's vertices, and only the normals of
// those and their neighbours change.
void AddMorphTargets(const Mesh& mesh, const GlbVertices& g, BinBuilder& bin, GlbAttributes* a) {
  if (mesh.morph_targets.empty()) return;
  const Eigen::MatrixXd N0 = ComputeVertexNormals(mesh.V, mesh.F);
  for (const auto& t : mesh.morph_targets) {
    const int pos = AddSparseDeltas(t.dV, gltf_detail::kMetresPerMillimetre, g.gv_vertex, bin);
    const Eigen::MatrixXd dN = ComputeVertexNormals(mesh.V + t.dV, mesh.F) - N0;
    a->target_acc.emplace_back(pos, AddSparseDeltas(dN, 1.0, g.gv_vertex, bin));
  }
}

GlbAttributes AddAttributes(const Mesh& mesh, const GlbVertices& g, bool uv, BinBuilder& bin) {
  const std::vector<int>& gv_vertex = g.gv_vertex;
  const std::vector<int>& gv_uv = g.gv_uv;
  const size_t ng = gv_vertex.size();
  const Eigen::MatrixXd N =
      mesh.N.rows() == mesh.V.rows() ? mesh.N : ComputeVertexNormals(mesh.V, mesh.F);

  std::vector<float> pos(ng * 3), nrm(ng * 3), tex, col;
  for (size_t i = 0; i < ng; ++i) {
    for (int c = 0; c < 3; ++c) {
      pos[i * 3 + c] =
          static_cast<float>(mesh.V(gv_vertex[i], c) * gltf_detail::kMetresPerMillimetre);
      nrm[i * 3 + c] = static_cast<float>(N(gv_vertex[i], c));
    }
  }
  GlbAttributes a;
  a.pos_acc = bin.AddFloats(pos, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
  a.nrm_acc = bin.AddFloats(nrm, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  if (uv) {
    tex.resize(ng * 2);
    for (size_t i = 0; i < ng; ++i) {
      const int t = gv_uv[i];
      tex[i * 2] = t < 0 ? 0.f : static_cast<float>(mesh.UV(t, 0));
      tex[i * 2 + 1] = t < 0 ? 0.f : static_cast<float>(1.0 - mesh.UV(t, 1));  // glTF: v down
    }
    a.tex_acc = bin.AddFloats(tex, TINYGLTF_TYPE_VEC2, 2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  }
  if (mesh.C.rows() == mesh.V.rows() && mesh.C.rows() > 0) {
    col.resize(ng * 3);
    for (size_t i = 0; i < ng; ++i)
      for (int c = 0; c < 3; ++c) col[i * 3 + c] = mesh.C(gv_vertex[i], c);
    a.col_acc = bin.AddFloats(col, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  }
  AddMorphTargets(mesh, g, bin, &a);
  return a;
}

// Materials and embedded textures: the glTF material of each mesh material.
Status AddMaterials(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options,
                    tinygltf::Model& model, BinBuilder& bin, std::vector<int>* out) {
  Status s = Status::Ok();
  std::vector<int>& gltf_material = *out;
  gltf_material.assign(mesh.materials.size(), -1);
  for (size_t i = 0; i < mesh.materials.size(); ++i) {
    const Material& m = mesh.materials[i];
    tinygltf::Material gm;
    gm.name = Utf8Name(m.name);
    gm.doubleSided = true;
    gm.pbrMetallicRoughness.baseColorFactor = {m.base_color.x(), m.base_color.y(), m.base_color.z(),
                                               1.0};
    gm.pbrMetallicRoughness.metallicFactor = 0.0;
    gm.pbrMetallicRoughness.roughnessFactor = 0.8;
    if (!m.texture.empty()) {
      std::vector<uint8_t> storage;
      const std::vector<uint8_t>* bytes = nullptr;
      const std::string format = TextureFormatOf(m, options);
      s = EncodeTexture(m, format, options, &storage, &bytes);
      if (!s.ok()) return Status::OutputError(path + ": " + s.message());
      tinygltf::Image image;
      image.name = Utf8Name(m.name);
      image.mimeType = format == "jpeg" ? "image/jpeg" : "image/png";
      image.bufferView = bin.AddView(bytes->data(), bytes->size(), 0);
      model.images.push_back(image);
      if (model.samplers.empty()) {
        tinygltf::Sampler sampler;
        sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
        sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
        sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
        model.samplers.push_back(sampler);
      }
      tinygltf::Texture texture;
      texture.source = static_cast<int>(model.images.size()) - 1;
      texture.sampler = 0;
      model.textures.push_back(texture);
      gm.pbrMetallicRoughness.baseColorTexture.index = static_cast<int>(model.textures.size()) - 1;
    }
    model.materials.push_back(gm);
    gltf_material[i] = static_cast<int>(model.materials.size()) - 1;
  }
  return Status::Ok();
}

// A mesh per part, named as the part (what three.js, Blender and Unity show as the object's
// name), each a node under one "head" node, and the scene. The parts' primitives share the
// vertex attributes and the morph targets' accessors, and every part mesh has every target
// (mesh.extras.targetNames, the same names in the same order). Returns the part nodes.
std::vector<int> AddPartMeshes(const Mesh& mesh, const GlbVertices& g, const GlbAttributes& a,
                               const std::vector<int>& gltf_material, tinygltf::Model& model,
                               BinBuilder& bin) {
  const Eigen::MatrixXi& GF = g.GF;
  tinygltf::Node root;
  root.name = "head";
  model.nodes.push_back(root);
  std::vector<int> part_nodes;
  for (size_t p = 0; p < mesh.parts.size(); ++p) {
    std::vector<uint32_t> idx;
    for (int f = 0; f < mesh.F.rows(); ++f) {
      if (mesh.face_part[f] != static_cast<int>(p)) continue;
      for (int k = 0; k < 3; ++k) idx.push_back(static_cast<uint32_t>(GF(f, k)));
    }
    if (idx.empty()) continue;
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.indices = bin.AddIndices(idx, g.gv_vertex.size());
    prim.attributes["POSITION"] = a.pos_acc;
    prim.attributes["NORMAL"] = a.nrm_acc;
    if (a.tex_acc >= 0) prim.attributes["TEXCOORD_0"] = a.tex_acc;
    if (a.col_acc >= 0) prim.attributes["COLOR_0"] = a.col_acc;
    if (mesh.parts[p].material >= 0) prim.material = gltf_material[mesh.parts[p].material];
    for (const auto& [pos, nrm] : a.target_acc)
      prim.targets.push_back({{"POSITION", pos}, {"NORMAL", nrm}});
    tinygltf::Mesh gmesh;
    gmesh.name = Utf8Name(mesh.parts[p].name);
    gmesh.primitives.push_back(prim);
    if (!mesh.morph_targets.empty()) {
      tinygltf::Value::Array names;
      for (const auto& t : mesh.morph_targets) names.emplace_back(Utf8Name(t.name));
      gmesh.extras =
          tinygltf::Value(tinygltf::Value::Object{{"targetNames", tinygltf::Value(names)}});
      gmesh.weights.assign(mesh.morph_targets.size(), 0.0);
    }
    model.meshes.push_back(gmesh);
    tinygltf::Node node;
    node.mesh = static_cast<int>(model.meshes.size()) - 1;
    node.name = gmesh.name;
    model.nodes.push_back(node);
    part_nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
  }
  model.nodes[0].children = part_nodes;
  tinygltf::Scene scene;
  scene.nodes = {0};
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  return part_nodes;
}

// One animation clip per morph animation: its times and every target's weights, one sampler
// that a channel of each part node uses.
void AddAnimations(const Mesh& mesh, const std::vector<int>& part_nodes, tinygltf::Model& model,
                   BinBuilder& bin) {
  for (const auto& a : mesh.animations) {
    std::vector<float> times(a.times.size()), weights(a.weights.size());
    for (int k = 0; k < a.times.size(); ++k) times[k] = static_cast<float>(a.times[k]);
    for (int k = 0; k < a.weights.rows(); ++k)
      for (int t = 0; t < a.weights.cols(); ++t)
        weights[k * a.weights.cols() + t] = static_cast<float>(a.weights(k, t));
    tinygltf::Animation ga;
    ga.name = Utf8Name(a.name);
    tinygltf::AnimationSampler sampler;
    sampler.input = bin.AddFloats(times, TINYGLTF_TYPE_SCALAR, 1, 0, true);
    sampler.output = bin.AddFloats(weights, TINYGLTF_TYPE_SCALAR, 1, 0, false);
    sampler.interpolation = "LINEAR";
    ga.samplers.push_back(sampler);
    for (int node : part_nodes) {
      tinygltf::AnimationChannel channel;
      channel.sampler = 0;
      channel.target_node = node;
      channel.target_path = "weights";
      ga.channels.push_back(channel);
    }
    model.animations.push_back(ga);
  }
}

}  // namespace

Status WriteGlb(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options) {
  Status s = ValidateMesh(mesh, path);
  if (!s.ok()) return Status::InvalidArgument(s.message());
  if (mesh.F.rows() == 0) return Status::InvalidArgument(path + ": a .glb needs triangles");

  const bool uv = mesh.has_uvs();
  const GlbVertices g = SplitUvCorners(mesh, uv);

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = Utf8Name(options.generator);
  model.asset.extras = tinygltf::Value(tinygltf::Value::Object{
      {gltf_detail::kUnitKey, tinygltf::Value(std::string(gltf_detail::kMetre))}});
  BinBuilder bin(&model);
  const GlbAttributes a = AddAttributes(mesh, g, uv, bin);
  std::vector<int> gltf_material;
  s = AddMaterials(path, mesh, options, model, bin, &gltf_material);
  if (!s.ok()) return s;
  const std::vector<int> part_nodes = AddPartMeshes(mesh, g, a, gltf_material, model, bin);
  AddAnimations(mesh, part_nodes, model, bin);
  bin.Finish();

  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, stream, false, true)) {
    return Status::OutputError(path + ": glTF serialization failed");
  }
  return WriteTextFileAtomically(path, stream.str());
}

}  // namespace headclone
