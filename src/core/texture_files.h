#pragma once
// Texture files that travel beside text mesh formats (.wrl, .iv, .obj). Internal to core.

#include <map>
#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/mesh_io.h"

namespace headclone {

struct TextureFiles {
  std::vector<std::string> file_of_material;  ///< per material: file name beside the model, or ""
  std::vector<std::string> written;           ///< full paths written (removed again on failure)
};

/// "png" or "jpeg" for a material's texture under `options` (texture_names_from_materials picks
/// by the texture_name's extension).
std::string TextureFormatOf(const Material& material, const MeshWriteOptions& options);

/// A material's texture encoded in `format` ("png" or "jpeg"): through options.encodings when
/// given (encoded once), else into `storage`. `*bytes` points at the result.
Status EncodeTexture(const Material& material, const std::string& format,
                     const MeshWriteOptions& options, std::vector<uint8_t>* storage,
                     const std::vector<uint8_t>** bytes);

/// Writes every material texture beside `model_path` as "<stem>_<material>.<ext>".
Status WriteTexturesBeside(const std::string& model_path, const Mesh& mesh,
                           const MeshWriteOptions& options, TextureFiles* files);

/// Removes the texture files a failed write left.
void RemoveTextureFiles(const TextureFiles& files);

/// True when `file` (which exists) lies inside `folder` once links are followed: the one check
/// behind every reference a model may make (ResolveFileReference, the glTF file callbacks).
bool StaysInside(const std::string& file, const std::string& folder);

/// Reads a whole file of at most `max_bytes`; errors name the file (`what` names the limit's
/// owner in the message, e.g. "a .glb").
Status ReadWholeFile(const std::string& path, uintmax_t max_bytes, const std::string& what,
                     std::string* bytes);

/// Textures a reader has decoded, by resolved path (several shapes often share one file).
using TextureCache = std::map<std::string, Image>;

/// Resolves a texture reference of `model_path` (ResolveTextureReference), records its file name in
/// `material`, and decodes it (once per file, through `cache`) unless options.load_textures is off.
/// Throws StatusError naming the model and the reference when it cannot be read.
void LoadTextureInto(const std::string& model_path, const std::string& reference,
                     const MeshReadOptions& options, TextureCache* cache, Material* material);

}  // namespace headclone
