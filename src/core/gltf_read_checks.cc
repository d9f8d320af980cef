// The glTF reader's checks before tinygltf parses a .glb (gltf_read_checks.h).
#include "core/gltf_read_checks.h"

#include <cctype>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "core/mesh_io.h"
#include "core/texture_files.h"

namespace headclone::gltf_detail {
namespace fs = std::filesystem;

namespace {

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

}  // namespace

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

}  // namespace headclone::gltf_detail
