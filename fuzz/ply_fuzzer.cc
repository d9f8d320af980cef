// Feeds Stanford PLY bytes (ascii or binary) to headclone::ReadMesh (ply_io.cc) as in.ply.

#include "core/mesh_io.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = headclone::fuzz::WriteInput("in.ply", data, size);
  headclone::Mesh mesh;
  (void)headclone::ReadMesh(path, &mesh);
  return 0;
}
