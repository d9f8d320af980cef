// Feeds expression scripts to headclone::ParseAnimationScript (animation_script.cc) with the generic head.

#include <string>

#include "animation/animation_script.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const headclone::GenericHead& generic = headclone::fuzz::Generic();
  const std::string text(reinterpret_cast<const char*>(data), size);
  headclone::AnimationScript script;
  (void)headclone::ParseAnimationScript(generic, text, "fuzz input", &script);
  return 0;
}
