// What the glTF reader checks before tinygltf sees a .glb (private to the glTF files; no
// tinygltf types): the confinement of external files to the model's folder, and the JSON chunk's
// URIs, required extensions and buffer bounds; and the length unit the reader and writer share.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"

namespace headclone::gltf_detail {

// glTF's unit is the metre, headclone's the millimetre: WriteGlb scales lengths by
// kMetresPerMillimetre and marks the file with asset.extras {kUnitKey: kMetre}; ReadGlb scales
// back (docs/formats.md: a file an older headclone wrote has no mark and is in millimetres).
constexpr double kMetresPerMillimetre = 0.001;
constexpr const char* kUnitKey = "unit";
constexpr const char* kMetre = "m";

// A .glb is read whole into memory (tinygltf parses it there): 1 GiB at the most.
constexpr uintmax_t kMaxGlbBytes = uintmax_t{1} << 30;

// The folder a .glb may take external buffers and images from, and why a file was refused.
struct GlbFolder {
  std::string base;
  std::string refused;
};

// tinygltf's file callbacks (FsCallbacks), `user` a GlbFolder: only a regular file inside the
// folder is ever opened, and nothing is written.
bool ConfinedFileExists(const std::string& file, void* user);
std::string KeepFilePath(const std::string& file, void*);
bool ConfinedReadWholeFile(std::vector<unsigned char>* out, std::string* err,
                           const std::string& file, void* user);
bool RefuseWriteWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&,
                          void*);

// Before tinygltf sees the file (it opens external URIs while it parses): every buffer and image
// URI follows the texture rules (ResolveFileReference: beside the model, no "..", no scheme but
// data:), and a required extension this reader does not implement is named instead of failing
// later with tinygltf's "Invalid byteLength". A file whose JSON chunk cannot be found here is
// left to tinygltf, which then refuses it.
Status CheckGlbJson(const std::string& path, const std::string& bytes);

}  // namespace headclone::gltf_detail
