#include "core/mesh_io.h"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "core/atomic_file.h"
#include "core/texture_files.h"

namespace headclone {
namespace fs = std::filesystem;

Status ReadMesh(const std::string& path, Mesh* mesh, const MeshReadOptions& options) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    return Status::InputError(path + ": is a folder, not a mesh file");
  const std::string ext = LowerExtension(path);
  Status s;
  if (ext == ".wrl" || ext == ".iv" || ext == ".vrml") {
    s = ReadInventorOrVrml(path, mesh, options);
  } else if (ext == ".obj") {
    s = ReadObj(path, mesh, options);
  } else if (ext == ".glb") {
    s = ReadGlb(path, mesh, options);
  } else if (ext == ".ply") {
    s = ReadPly(path, mesh, options);
  } else {
    return Status::InputError(path + ": unsupported mesh format '" + ext +
                              "' (readable: .wrl, .iv, .obj, .glb, .ply)");
  }
  return s;
}

Status WriteMesh(const std::string& path, const Mesh& mesh, const MeshWriteOptions& options) {
  if (options.texture_format != "png" && options.texture_format != "jpeg") {
    return Status::InvalidArgument("texture format must be png or jpeg, not '" +
                                   options.texture_format + "'");
  }
  const std::string ext = LowerExtension(path);
  if (ext == ".wrl") return WriteVrml(path, mesh, options);
  if (ext == ".iv") return WriteInventor(path, mesh, options);
  if (ext == ".obj") return WriteObj(path, mesh, options);
  if (ext == ".glb") return WriteGlb(path, mesh, options);
  return Status::InvalidArgument(path + ": unsupported output format '" + ext +
                                 "' (writable: .wrl, .iv, .obj, .glb)");
}

void CheckMeshSize(const std::string& path, size_t vertices, size_t faces,
                   const MeshReadOptions& options) {
  if (static_cast<int64_t>(vertices) > options.max_vertices) {
    throw StatusError{Status::InputError(path + ": more than " +
                                         std::to_string(options.max_vertices) +
                                         " vertices, more than headclone reads")};
  }
  if (static_cast<int64_t>(faces) > options.max_faces) {
    throw StatusError{Status::InputError(path + ": more than " + std::to_string(options.max_faces) +
                                         " triangles, more than headclone reads")};
  }
}

bool StaysInside(const std::string& file, const std::string& folder) {
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(file, ec);
  if (ec) return false;
  const fs::path rel = real.lexically_relative(fs::weakly_canonical(folder, ec));
  return !ec && !rel.empty() && *rel.begin() != "..";
}

Status ReadWholeFile(const std::string& path, uintmax_t max_bytes, const std::string& what,
                     std::string* bytes) {
  std::error_code ec;
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) return Status::InputError(path + ": cannot read: " + ec.message());
  if (size > max_bytes) {
    return Status::InputError(path + ": " + std::to_string(size >> 20) + " MiB, more than the " +
                              std::to_string(max_bytes >> 20) + " MiB " + what + " may have");
  }
  bytes->assign(static_cast<size_t>(size), '\0');
  std::ifstream in(path, std::ios::binary);
  in.read(bytes->data(), static_cast<std::streamsize>(size));
  if (!in || in.gcount() != static_cast<std::streamsize>(size))
    return Status::InputError(path + ": cannot read (the file changed while it was read?)");
  return Status::Ok();
}

Status ResolveFileReference(const std::string& model_path, const std::string& what,
                            const std::string& reference, std::string* resolved) {
  auto refuse = [&](const std::string& why) {
    return Status::InputError(model_path + ": " + what + " '" + reference + "' refused: " + why);
  };
  if (reference.empty()) return refuse("empty");
  if (reference.find('\0') != std::string::npos) return refuse("it contains a NUL character");
  if (reference.find("://") != std::string::npos || reference.rfind("//", 0) == 0 ||
      reference.rfind("data:", 0) == 0 || reference.rfind("file:", 0) == 0) {
    return refuse("URLs are not followed; put the file beside the model");
  }
  const fs::path ref(reference);
  if (ref.is_absolute() || reference[0] == '/' || reference[0] == '\\' ||
      (reference.size() > 1 && reference[1] == ':')) {
    return refuse("absolute paths are not allowed; use a path relative to the model's folder");
  }
  for (const auto& component : ref) {
    if (component == "..") return refuse("'..' would leave the model's folder");
  }
  const fs::path folder = fs::path(model_path).parent_path();
  const fs::path full = (folder / ref).lexically_normal();
  std::error_code ec;
  const fs::file_status st = fs::status(full, ec);
  if (!ec && st.type() != fs::file_type::not_found) {
    // Only a regular file is opened (a FIFO or a device would block or never end), and only one
    // that stays inside the folder once links are followed.
    if (st.type() != fs::file_type::regular) return refuse("not a regular file");
    if (!StaysInside(full.string(), folder.empty() ? "." : folder.string()))
      return refuse("a link that leads outside the model's folder");
  }
  *resolved = full.string();
  return Status::Ok();
}

Status ResolveTextureReference(const std::string& model_path, const std::string& reference,
                               std::string* resolved) {
  return ResolveFileReference(model_path, "texture reference", reference, resolved);
}

std::string TextureFormatOf(const Material& material, const MeshWriteOptions& options) {
  if (options.texture_names_from_materials) {
    std::string ext = fs::path(material.texture_name).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".jpg" || ext == ".jpeg") return "jpeg";
    if (ext == ".png") return "png";
  }
  return options.texture_format;
}

Status EncodeTexture(const Material& m, const std::string& format, const MeshWriteOptions& options,
                     std::vector<uint8_t>* storage, const std::vector<uint8_t>** bytes) {
  ImageWriteOptions wo;
  wo.jpeg_quality = options.jpeg_quality;
  if (!options.encodings) {
    *bytes = storage;
    return EncodeImage(m.texture, format, storage, wo);
  }
  const std::string_view pixels(reinterpret_cast<const char*>(m.texture.pixels.data()),
                                m.texture.pixels.size() * sizeof(float));
  const TextureEncodings::Key key{std::hash<std::string_view>{}(pixels),
                                  m.texture.width,
                                  m.texture.height,
                                  m.texture.channels,
                                  format == "jpeg" ? options.jpeg_quality : 0,
                                  format};
  auto it = options.encodings->bytes.find(key);
  if (it == options.encodings->bytes.end()) {
    Status s = EncodeImage(m.texture, format, storage, wo);
    if (!s.ok()) return s;
    it = options.encodings->bytes.emplace(key, std::move(*storage)).first;
  }
  *bytes = &it->second;
  return Status::Ok();
}

Status WriteTexturesBeside(const std::string& model_path, const Mesh& mesh,
                           const MeshWriteOptions& options, TextureFiles* files) {
  files->file_of_material.assign(mesh.materials.size(), "");
  const fs::path model(model_path);
  auto safe = [](const std::string& n) {
    std::string out;
    for (char c : n)
      out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')
                 ? c
                 : '_';
    return out;
  };
  for (size_t i = 0; i < mesh.materials.size(); ++i) {
    const Material& m = mesh.materials[i];
    if (m.texture.empty()) continue;
    const std::string ext = TextureFormatOf(m, options) == "jpeg" ? ".jpg" : ".png";
    std::string name;
    if (options.texture_names_from_materials && !m.texture_name.empty()) {
      name = safe(fs::path(m.texture_name).stem().string()) + ext;
    } else {
      name = model.stem().string() + "_" +
             safe(m.name.empty() ? "material" + std::to_string(i) : m.name) + ext;
    }
    const std::string full = (model.parent_path() / name).string();
    std::vector<uint8_t> storage;
    const std::vector<uint8_t>* bytes = nullptr;
    Status s = EncodeTexture(m, TextureFormatOf(m, options), options, &storage, &bytes);
    files->file_of_material[i] = name;
    if (s.ok() && options.encodings) {
      const auto it = options.encodings->files.find(full);
      if (it != options.encodings->files.end() && it->second == bytes) continue;  // written
    }
    if (s.ok()) {
      s = WriteFileAtomically(full, [&](const std::string& tmp) {
        errno = 0;
        std::ofstream out(tmp, std::ios::binary);
        out.write(reinterpret_cast<const char*>(bytes->data()),
                  static_cast<std::streamsize>(bytes->size()));
        out.close();
        return out ? Status::Ok()
                   : Status::OutputError(full + ": cannot write the texture: " +
                                         (errno ? std::strerror(errno) : "unknown error"));
      });
    }
    if (!s.ok()) {
      RemoveTextureFiles(*files);
      return Status::OutputError(s.message());
    }
    files->written.push_back(full);
    if (options.encodings) options.encodings->files[full] = bytes;
  }
  return Status::Ok();
}

void LoadTextureInto(const std::string& model_path, const std::string& reference,
                     const MeshReadOptions& options, TextureCache* cache, Material* material) {
  std::string resolved;
  ThrowIfError(ResolveTextureReference(model_path, reference, &resolved));
  material->texture_name = fs::path(resolved).filename().string();
  if (!options.load_textures) return;
  auto cached = cache->find(resolved);
  if (cached == cache->end()) {
    Image image;
    Status s = ReadImage(resolved, &image, options.image);
    if (!s.ok()) {
      throw StatusError{Status::InputError(model_path + ": texture '" + reference +
                                           "' cannot be read: " + s.message())};
    }
    cached = cache->emplace(resolved, std::move(image)).first;
  }
  material->texture = cached->second;
}

void RemoveTextureFiles(const TextureFiles& files) {
  std::error_code ec;
  for (const auto& f : files.written) fs::remove(f, ec);
}

}  // namespace headclone
