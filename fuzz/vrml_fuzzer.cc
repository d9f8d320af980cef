// Feeds VRML97 / Open Inventor text to headclone::ReadMesh (vrml_prescan.cc, then Coin3D in
// vrml_read.cc): written as in.iv when it starts with "#Inventor", else as in.wrl.

#include <spdlog/spdlog.h>

#include <cstring>

#include "core/mesh_io.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool quiet = (spdlog::set_level(spdlog::level::err), true);
  (void)quiet;
  const bool inventor = size >= 9 && std::memcmp(data, "#Inventor", 9) == 0;
  const std::string path = headclone::fuzz::WriteInput(inventor ? "in.iv" : "in.wrl", data, size);
  headclone::Mesh mesh;
  (void)headclone::ReadMesh(path, &mesh);
  return 0;
}
