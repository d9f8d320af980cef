// Feeds MPEG-4 FAP text streams to headclone::ParseFapStream (fap_stream.cc).

#include <string>

#include "animation/fap_stream.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  headclone::FapStream stream;
  (void)headclone::ParseFapStream(text, "fuzz input", &stream);
  return 0;
}
