// Feeds Wavefront OBJ (+ MTL) text to headclone::ReadMesh (obj_io.cc): the bytes before a line
// "#--mtl--" go to in.obj, the bytes after it to in.mtl (empty without the separator).

#include <string_view>

#include "core/mesh_io.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kSeparator = "\n#--mtl--\n";
  const size_t cut = text.find(kSeparator);
  const size_t obj_size = cut == std::string_view::npos ? size : cut + 1;
  const size_t mtl_start = cut == std::string_view::npos ? size : cut + kSeparator.size();
  headclone::fuzz::WriteInput("in.mtl", data + mtl_start, size - mtl_start);
  const std::string path = headclone::fuzz::WriteInput("in.obj", data, obj_size);
  headclone::Mesh mesh;
  (void)headclone::ReadMesh(path, &mesh);
  return 0;
}
