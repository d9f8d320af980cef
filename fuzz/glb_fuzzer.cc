// Feeds glTF 2.0 binary bytes to headclone::ReadMesh (tinygltf, gltf_read.cc) as in.glb.

#include "core/mesh_io.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = headclone::fuzz::WriteInput("in.glb", data, size);
  headclone::Mesh mesh;
  (void)headclone::ReadMesh(path, &mesh);
  return 0;
}
