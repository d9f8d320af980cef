#pragma once
// Texture files that travel beside text mesh formats (.wrl, .iv, .obj). Internal to core.

#include <string>
#include <vector>

#include "core/mesh.h"
#include "core/mesh_io.h"

namespace headclone {

struct TextureFiles {
  std::vector<std::string> file_of_material;  ///< per material: file name beside the model, or ""
  std::vector<std::string> written;           ///< full paths written (removed again on failure)
};

/// Writes every material texture beside `model_path` as "<stem>_<material>.<ext>".
Status WriteTexturesBeside(const std::string& model_path, const Mesh& mesh,
                           const MeshWriteOptions& options, TextureFiles* files);

/// Removes the texture files a failed write left.
void RemoveTextureFiles(const TextureFiles& files);

}  // namespace headclone
