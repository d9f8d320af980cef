// glTF 2.0 binary (.glb) through tinygltf: the only file that includes it. Writes one mesh with a
// primitive per part, embedded textures, named morph targets (mesh.extras.targetNames) and
// animation clips of their weights; reads the same back (plus scans from elsewhere).
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/mesh_io.h"
#include "core/texture_files.h"

namespace headclone {
namespace fs = std::filesystem;

namespace {

// ----------------------------------------------------------------------------------- writing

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

  int AddIndices(const std::vector<uint32_t>& idx) {
    tinygltf::Accessor acc;
    acc.bufferView = AddView(idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    acc.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    acc.type = TINYGLTF_TYPE_SCALAR;
    acc.count = idx.size();
    model_->accessors.push_back(acc);
    return static_cast<int>(model_->accessors.size()) - 1;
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

}  // namespace

Status WriteGlb(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options) {
  Status s = ValidateMesh(mesh, path);
  if (!s.ok()) return Status::InvalidArgument(s.message());
  if (mesh.F.rows() == 0) return Status::InvalidArgument(path + ": a .glb needs triangles");

  // glTF has one index per corner: split vertices that carry several texture coordinates.
  const bool uv = mesh.has_uvs();
  std::vector<int> gv_vertex, gv_uv;
  Eigen::MatrixXi GF(mesh.F.rows(), 3);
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
  const size_t ng = gv_vertex.size();
  const Eigen::MatrixXd N =
      mesh.N.rows() == mesh.V.rows() ? mesh.N : ComputeVertexNormals(mesh.V, mesh.F);

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = options.generator;
  BinBuilder bin(&model);

  std::vector<float> pos(ng * 3), nrm(ng * 3), tex, col;
  for (size_t i = 0; i < ng; ++i) {
    for (int c = 0; c < 3; ++c) {
      pos[i * 3 + c] = static_cast<float>(mesh.V(gv_vertex[i], c));
      nrm[i * 3 + c] = static_cast<float>(N(gv_vertex[i], c));
    }
  }
  const int pos_acc = bin.AddFloats(pos, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
  const int nrm_acc =
      bin.AddFloats(nrm, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  int tex_acc = -1, col_acc = -1;
  if (uv) {
    tex.resize(ng * 2);
    for (size_t i = 0; i < ng; ++i) {
      const int t = gv_uv[i];
      tex[i * 2] = t < 0 ? 0.f : static_cast<float>(mesh.UV(t, 0));
      tex[i * 2 + 1] = t < 0 ? 0.f : static_cast<float>(1.0 - mesh.UV(t, 1));  // glTF: v down
    }
    tex_acc = bin.AddFloats(tex, TINYGLTF_TYPE_VEC2, 2, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  }
  if (mesh.C.rows() == mesh.V.rows() && mesh.C.rows() > 0) {
    col.resize(ng * 3);
    for (size_t i = 0; i < ng; ++i)
      for (int c = 0; c < 3; ++c) col[i * 3 + c] = mesh.C(gv_vertex[i], c);
    col_acc = bin.AddFloats(col, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, false);
  }
  std::vector<int> target_acc;
  for (const auto& t : mesh.morph_targets) {
    std::vector<float> d(ng * 3);
    for (size_t i = 0; i < ng; ++i)
      for (int c = 0; c < 3; ++c) d[i * 3 + c] = static_cast<float>(t.dV(gv_vertex[i], c));
    target_acc.push_back(
        bin.AddFloats(d, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true));
  }

  // Materials and embedded textures.
  std::vector<int> gltf_material(mesh.materials.size(), -1);
  for (size_t i = 0; i < mesh.materials.size(); ++i) {
    const Material& m = mesh.materials[i];
    tinygltf::Material gm;
    gm.name = m.name;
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
      image.name = m.name;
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

  tinygltf::Mesh gmesh;
  gmesh.name = "head";
  for (size_t p = 0; p < mesh.parts.size(); ++p) {
    std::vector<uint32_t> idx;
    for (int f = 0; f < mesh.F.rows(); ++f) {
      if (mesh.face_part[f] != static_cast<int>(p)) continue;
      for (int k = 0; k < 3; ++k) idx.push_back(static_cast<uint32_t>(GF(f, k)));
    }
    if (idx.empty()) continue;
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.indices = bin.AddIndices(idx);
    prim.attributes["POSITION"] = pos_acc;
    prim.attributes["NORMAL"] = nrm_acc;
    if (tex_acc >= 0) prim.attributes["TEXCOORD_0"] = tex_acc;
    if (col_acc >= 0) prim.attributes["COLOR_0"] = col_acc;
    if (mesh.parts[p].material >= 0) prim.material = gltf_material[mesh.parts[p].material];
    for (int a : target_acc) prim.targets.push_back({{"POSITION", a}});
    prim.extras =
        tinygltf::Value(tinygltf::Value::Object{{"part", tinygltf::Value(mesh.parts[p].name)}});
    gmesh.primitives.push_back(prim);
  }
  if (!mesh.morph_targets.empty()) {
    tinygltf::Value::Array names;
    for (const auto& t : mesh.morph_targets) names.emplace_back(t.name);
    gmesh.extras =
        tinygltf::Value(tinygltf::Value::Object{{"targetNames", tinygltf::Value(names)}});
    gmesh.weights.assign(mesh.morph_targets.size(), 0.0);
  }
  model.meshes.push_back(gmesh);
  tinygltf::Node node;
  node.mesh = 0;
  node.name = "head";
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  for (const auto& a : mesh.animations) {
    std::vector<float> times(a.times.size()), weights(a.weights.size());
    for (int k = 0; k < a.times.size(); ++k) times[k] = static_cast<float>(a.times[k]);
    for (int k = 0; k < a.weights.rows(); ++k)
      for (int t = 0; t < a.weights.cols(); ++t)
        weights[k * a.weights.cols() + t] = static_cast<float>(a.weights(k, t));
    tinygltf::Animation ga;
    ga.name = a.name;
    tinygltf::AnimationSampler sampler;
    sampler.input = bin.AddFloats(times, TINYGLTF_TYPE_SCALAR, 1, 0, true);
    sampler.output = bin.AddFloats(weights, TINYGLTF_TYPE_SCALAR, 1, 0, false);
    sampler.interpolation = "LINEAR";
    ga.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = 0;
    channel.target_node = 0;
    channel.target_path = "weights";
    ga.channels.push_back(channel);
    model.animations.push_back(ga);
  }
  bin.Finish();

  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, stream, false, true)) {
    return Status::OutputError(path + ": glTF serialization failed");
  }
  return WriteTextFileAtomically(path, stream.str());
}

// ----------------------------------------------------------------------------------- reading

namespace {

// A .glb is read whole into memory (tinygltf parses it there): 1 GiB at the most.
constexpr uintmax_t kMaxGlbBytes = uintmax_t{1} << 30;

// The folder a .glb may take external buffers and images from, and why a file was refused.
struct GlbFolder {
  std::string base;
  std::string refused;
};

// tinygltf looks for an external file at "BASE/URI" and then at "./URI" (the working directory):
// only a regular file inside BASE, also once links are followed, is ever opened. The URIs were
// already checked by CheckGlbJson; this holds whatever tinygltf makes of them.
bool Confined(const std::string& file, const GlbFolder& folder) {
  const fs::path rel = fs::path(file).lexically_normal().lexically_relative(
      fs::path(folder.base).lexically_normal());
  if (rel.empty() || *rel.begin() == ".." || *rel.begin() == ".") return false;
  for (const auto& c : rel)
    if (c == "..") return false;
  std::error_code ec;
  return fs::is_regular_file(file, ec) && StaysInside(file, folder.base);
}

bool ConfinedFileExists(const std::string& file, void* user) {
  return Confined(file, *static_cast<GlbFolder*>(user));
}

std::string KeepFilePath(const std::string& file, void*) { return file; }  // no ~ or $VAR

bool ConfinedReadWholeFile(std::vector<unsigned char>* out, std::string* err,
                           const std::string& file, void* user) {
  auto* folder = static_cast<GlbFolder*>(user);
  if (!Confined(file, *folder)) {
    folder->refused = "external file '" + file +
                      "' refused: outside the model's folder or not a "
                      "regular file";
    *err = folder->refused;
    return false;
  }
  std::string bytes;
  const Status s = ReadWholeFile(file, kMaxGlbBytes, "a glTF buffer", &bytes);
  if (!s.ok()) {
    *err = s.message();
    return false;
  }
  out->assign(bytes.begin(), bytes.end());
  return true;
}

bool RefuseWriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&,
                          void*) {
  *err = "headclone's glTF reader writes nothing";
  return false;
}

// %XX escapes undone, as tinygltf does before it opens a URI.
std::string PercentDecoded(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// The extensions a file may require that this reader handles (it reads materials' base colour
// and ignores how a viewer would shade them; quantized attributes are normalized integers).
const std::set<std::string> kReadableRequiredExtensions = {"KHR_materials_unlit",
                                                           "KHR_mesh_quantization"};

// Before tinygltf sees the file (it opens external URIs while it parses): every buffer and image
// URI follows the texture rules (ResolveFileReference: beside the model, no "..", no scheme but
// data:), and a required extension this reader does not implement is named instead of failing
// later with tinygltf's "Invalid byteLength". A file whose JSON chunk cannot be found here is
// left to tinygltf, which then refuses it.
Status CheckGlbJson(const std::string& path, const std::string& bytes) {
  auto u32 = [&](size_t at) {
    uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  if (bytes.size() < 20 || std::memcmp(bytes.data(), "glTF", 4) != 0 ||
      u32(16) != 0x4E4F534Au)  // "JSON"
    return Status::Ok();
  const size_t length = u32(12);
  if (length > bytes.size() - 20) return Status::Ok();
  const nlohmann::json j =
      nlohmann::json::parse(bytes.begin() + 20, bytes.begin() + 20 + length, nullptr, false);
  if (!j.is_object()) return Status::Ok();
  if (auto r = j.find("extensionsRequired"); r != j.end() && r->is_array()) {
    std::string missing;
    for (const auto& e : *r) {
      if (!e.is_string() || kReadableRequiredExtensions.count(e.get<std::string>())) continue;
      missing += (missing.empty() ? "" : ", ") + e.get<std::string>();
    }
    if (!missing.empty()) {
      return Status::InputError(path + ": requires the glTF extension(s) " + missing +
                                ", which headclone does not read (export the file without "
                                "mesh compression)");
    }
  }
  // Buffer views inside their buffers, and the GLB's own buffer inside its BIN chunk: tinygltf
  // hands an image's view to the image callback without checking it (a heap over-read).
  const size_t json_end = 20 + ((length + 3) & ~size_t{3});
  size_t bin_size = 0;
  if (json_end + 8 <= bytes.size() && u32(json_end + 4) == 0x004E4942u)  // "BIN\0"
    bin_size = std::min<size_t>(u32(json_end), bytes.size() - json_end - 8);
  auto whole = [](const nlohmann::json& v) {
    return v.is_number_unsigned() ? v.get<uint64_t>() : 0;
  };
  std::vector<uint64_t> buffer_size;
  if (auto b = j.find("buffers"); b != j.end() && b->is_array()) {
    for (const auto& buf : *b) {
      const uint64_t n =
          buf.is_object() && buf.contains("byteLength") ? whole(buf["byteLength"]) : 0;
      const bool in_glb = buffer_size.empty() && buf.is_object() && !buf.contains("uri");
      if (in_glb && n > bin_size) {
        return Status::InputError(path + ": buffer 0 is " + std::to_string(n) +
                                  " bytes, more than the file's binary chunk (" +
                                  std::to_string(bin_size) + ")");
      }
      buffer_size.push_back(n);
    }
  }
  if (auto views = j.find("bufferViews"); views != j.end() && views->is_array()) {
    for (size_t i = 0; i < views->size(); ++i) {
      const auto& v = (*views)[i];
      if (!v.is_object()) continue;
      const uint64_t b = v.contains("buffer") ? whole(v["buffer"]) : 0;
      const uint64_t off = v.contains("byteOffset") ? whole(v["byteOffset"]) : 0;
      const uint64_t len = v.contains("byteLength") ? whole(v["byteLength"]) : 0;
      if (b >= buffer_size.size() || off > buffer_size[b] || len > buffer_size[b] - off) {
        return Status::InputError(path + ": buffer view " + std::to_string(i) +
                                  " reaches past the end of its buffer (truncated file?)");
      }
    }
  }
  for (const char* list : {"buffers", "images"}) {
    const auto arr = j.find(list);
    if (arr == j.end() || !arr->is_array()) continue;
    for (size_t i = 0; i < arr->size(); ++i) {
      const auto& item = (*arr)[i];
      if (!item.is_object() || !item.contains("uri") || !item["uri"].is_string()) continue;
      const std::string uri = item["uri"].get<std::string>();
      if (uri.rfind("data:", 0) == 0) continue;
      std::string resolved;
      const std::string what = std::string(list == std::string("buffers") ? "buffer " : "image ") +
                               std::to_string(i) + "'s URI";
      Status s = ResolveFileReference(path, what, PercentDecoded(uri), &resolved);
      if (!s.ok()) return s;
    }
  }
  return Status::Ok();
}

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

  // Reads accessor `index` as floats (normalized integers scaled to [0,1]); `comps` per element.
  std::vector<float> Floats(int index, int comps) const {
    const auto& acc = Get(index);
    const int ncomp = tinygltf::GetNumComponentsInType(acc.type);
    if (ncomp != comps) Fail("accessor " + std::to_string(index) + " has the wrong element type");
    const unsigned char* base = Data(acc, index);
    const int csize = tinygltf::GetComponentSizeInBytes(acc.componentType);
    const size_t stride = Stride(acc, index);
    std::vector<float> out(acc.count * comps);
    for (size_t i = 0; i < acc.count; ++i) {
      for (int c = 0; c < comps; ++c) {
        const unsigned char* p = base + i * stride + c * csize;
        float v = 0;
        switch (acc.componentType) {
          case TINYGLTF_COMPONENT_TYPE_FLOAT:
            std::memcpy(&v, p, 4);
            break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            v = *p / 255.f;
            break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t u;
            std::memcpy(&u, p, 2);
            v = u / 65535.f;
            break;
          }
          default:
            Fail("accessor " + std::to_string(index) + " has an unsupported component type");
        }
        if (!std::isfinite(v))
          Fail("accessor " + std::to_string(index) + " contains NaN or infinite values");
        out[i * comps + c] = v;
      }
    }
    return out;
  }

  std::vector<uint32_t> Indices(int index) const {
    const auto& acc = Get(index);
    if (acc.type != TINYGLTF_TYPE_SCALAR) Fail("index accessor is not scalar");
    const unsigned char* base = Data(acc, index);
    const size_t stride = Stride(acc, index);
    std::vector<uint32_t> out(acc.count);
    for (size_t i = 0; i < acc.count; ++i) {
      const unsigned char* p = base + i * stride;
      switch (acc.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          out[i] = *p;
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          uint16_t u;
          std::memcpy(&u, p, 2);
          out[i] = u;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
          std::memcpy(&out[i], p, 4);
          break;
        default:
          Fail("index accessor has an unsupported component type");
      }
    }
    return out;
  }

  const tinygltf::Accessor& Get(int index) const {
    if (index < 0 || index >= static_cast<int>(model.accessors.size())) {
      Fail("accessor " + std::to_string(index) + " does not exist");
    }
    const auto& acc = model.accessors[index];
    if (acc.sparse.isSparse) Fail("sparse accessors are not supported");
    return acc;
  }
  size_t Stride(const tinygltf::Accessor& acc, int index) const {
    const int s = acc.ByteStride(model.bufferViews[acc.bufferView]);
    if (s <= 0) Fail("accessor " + std::to_string(index) + " has an invalid stride");
    return static_cast<size_t>(s);
  }
  const unsigned char* Data(const tinygltf::Accessor& acc, int index) const {
    if (acc.bufferView < 0 || acc.bufferView >= static_cast<int>(model.bufferViews.size())) {
      Fail("accessor " + std::to_string(index) + " has no buffer view");
    }
    const auto& view = model.bufferViews[acc.bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) {
      Fail("buffer view " + std::to_string(acc.bufferView) + " has no buffer");
    }
    const auto& buffer = model.buffers[view.buffer];
    const int csize = tinygltf::GetComponentSizeInBytes(acc.componentType);
    const int ncomp = tinygltf::GetNumComponentsInType(acc.type);
    if (csize <= 0 || ncomp <= 0)
      Fail("accessor " + std::to_string(index) + " has an unknown component or element type");
    const size_t elem = static_cast<size_t>(csize) * static_cast<size_t>(ncomp);
    const size_t stride = Stride(acc, index);
    // Every bound checked without overflow: offsets and counts come from the file.
    const size_t size = buffer.data.size();
    bool inside = view.byteOffset <= size && view.byteLength <= size - view.byteOffset &&
                  acc.byteOffset <= view.byteLength;
    if (inside && acc.count > 0) {
      inside = acc.count - 1 <= (std::numeric_limits<size_t>::max() - elem) / stride &&
               (acc.count - 1) * stride + elem <= view.byteLength - acc.byteOffset;
    }
    if (!inside) {
      Fail("accessor " + std::to_string(index) +
           " reaches past the end of its buffer (truncated file?)");
    }
    return buffer.data.data() + view.byteOffset + acc.byteOffset;
  }
  [[noreturn]] void Fail(const std::string& message) const {
    throw StatusError{Status::InputError(path + ": " + message)};
  }
};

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

}  // namespace

Status ReadGlb(const std::string& path, Mesh* out, const MeshReadOptions& options) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Status::InputError(path + ": no such file");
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
  tinygltf::Model model;
  std::string err, warn;
  if (!loader.LoadBinaryFromMemory(&model, &err, &warn,
                                   reinterpret_cast<const unsigned char*>(bytes.data()),
                                   static_cast<unsigned int>(bytes.size()), folder.base)) {
    if (!folder.refused.empty()) return Status::InputError(path + ": " + folder.refused);
    return Status::InputError(path + ": not a valid glTF binary: " + (err.empty() ? warn : err));
  }
  bytes = {};
  Mesh mesh;
  try {
    AccessorReader reader{model, path};
    std::map<int, int> material_of;
    auto material_for = [&](int gm) -> int {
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
    };

    std::vector<Eigen::RowVector3d> V, Nrm;  // Nrm: as the file gives them (for welding)
    std::vector<Eigen::RowVector2d> UV;
    std::vector<Eigen::RowVector3f> C;
    std::vector<Eigen::RowVector3i> F;
    std::vector<int> face_part;
    bool any_uv = false, all_color = true;
    std::map<std::pair<int, int>, int> block;  // (position accessor, node) -> vertex offset
    int targets_mesh = -1, targets_offset = 0, targets_count = 0, targets_pos_acc = -1;

    // One node's meshes, in the world frame M.
    auto add_node = [&](int ni, const Eigen::Matrix4d& M) {
      const auto& node = model.nodes[ni];
      if (node.mesh >= 0) {
        if (node.mesh >= static_cast<int>(model.meshes.size()))
          reader.Fail("mesh index out of range");
        const auto& gm = model.meshes[node.mesh];
        for (size_t pi = 0; pi < gm.primitives.size(); ++pi) {
          const auto& prim = gm.primitives[pi];
          if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
          auto pos_it = prim.attributes.find("POSITION");
          if (pos_it == prim.attributes.end()) reader.Fail("primitive without POSITION");
          const int nv = static_cast<int>(reader.Get(pos_it->second).count);
          auto key = std::make_pair(pos_it->second, ni);
          int base;
          if (auto it = block.find(key); it != block.end()) {
            base = it->second;
          } else {
            base = static_cast<int>(V.size());
            block[key] = base;
            const auto p = reader.Floats(pos_it->second, 3);
            for (int i = 0; i < nv; ++i) {
              const Eigen::Vector4d q =
                  M * Eigen::Vector4d(p[i * 3], p[i * 3 + 1], p[i * 3 + 2], 1);
              V.emplace_back(q.x(), q.y(), q.z());
              CheckMeshSize(path, V.size(), F.size(), options);
            }
            if (auto n = prim.attributes.find("NORMAL"); n != prim.attributes.end()) {
              const auto nr = reader.Floats(n->second, 3);
              if (nr.size() != static_cast<size_t>(nv) * 3)
                reader.Fail("NORMAL count differs from POSITION");
              Nrm.resize(base, Eigen::RowVector3d::Zero());
              for (int i = 0; i < nv; ++i)
                Nrm.emplace_back(nr[i * 3], nr[i * 3 + 1], nr[i * 3 + 2]);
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
              targets_pos_acc = pos_it->second;
            }
          }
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
          if (prim.extras.IsObject() && prim.extras.Has("part") &&
              prim.extras.Get("part").IsString()) {
            pname = prim.extras.Get("part").Get<std::string>();
          } else if (gm.primitives.size() > 1) {
            pname += "_" + std::to_string(pi);
          }
          mesh.parts.push_back({pname, material_for(prim.material)});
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
      }
    };
    // The node hierarchy, depth first in the file's order, without recursion (a chain of nodes
    // may be as long as the file allows). glTF's hierarchy is a forest: a node reached a second
    // time (two parents, a cycle, a root listed twice) is refused, so every node is read once
    // and a file cannot make the walk exponential.
    std::vector<char> reached(model.nodes.size(), 0);
    std::vector<std::pair<int, Eigen::Matrix4d>> pending;
    auto walk = [&](int root) {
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
        add_node(ni, M);
        for (auto c = node.children.rbegin(); c != node.children.rend(); ++c)
          pending.emplace_back(*c, M);
      }
    };
    const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (model.scenes.empty()) {  // every node that is nobody's child is a root
      std::vector<char> is_child(model.nodes.size(), 0);
      for (const auto& n : model.nodes)
        for (int c : n.children)
          if (c >= 0 && c < static_cast<int>(model.nodes.size())) is_child[c] = 1;
      for (size_t i = 0; i < model.nodes.size(); ++i)
        if (!is_child[i]) walk(static_cast<int>(i));
      for (size_t i = 0; i < model.nodes.size(); ++i)
        if (!reached[i]) reader.Fail("node " + std::to_string(i) + " is in a cycle");
    } else {
      if (scene >= static_cast<int>(model.scenes.size()))
        reader.Fail("default scene does not exist");
      for (int ni : model.scenes[scene].nodes) walk(ni);
    }
    if (V.empty()) reader.Fail("contains no triangle mesh");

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

    // Morph targets and their weight animations (for the one mesh that has targets).
    if (targets_mesh >= 0) {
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
        target.name =
            t < names.size() && !names[t].empty() ? names[t] : "target" + std::to_string(t);
        target.dV = Eigen::MatrixXd::Zero(mesh.V.rows(), 3);
        auto it = prim0.targets[t].find("POSITION");
        if (it != prim0.targets[t].end()) {
          const auto d = reader.Floats(it->second, 3);
          if (d.size() != static_cast<size_t>(targets_count) * 3)
            reader.Fail("morph target size differs from POSITION");
          for (int i = 0; i < targets_count; ++i)
            for (int c = 0; c < 3; ++c) target.dV(targets_offset + i, c) = d[i * 3 + c];
        }
        mesh.morph_targets.push_back(std::move(target));
      }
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
    WeldTextureSeams(Nrm, &mesh);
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
