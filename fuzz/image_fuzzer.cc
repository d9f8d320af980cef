// Feeds encoded image bytes (PNG, JPEG, ...) to headclone::DecodeImage (OpenImageIO, image_io.cc)
// with the default ImageReadOptions limits.

#include <vector>

#include "core/image.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<uint8_t> bytes(data, data + size);
  headclone::Image image;
  (void)headclone::DecodeImage(bytes, "fuzz input", &image);
  return 0;
}
