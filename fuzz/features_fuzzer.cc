// Feeds features.json bytes to headclone::ReadFeaturesJson (photo_features.cc) with the generic
// head, written as features.json.

#include "features/photo_features.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const headclone::GenericHead& generic = headclone::fuzz::Generic();
  const std::string path = headclone::fuzz::WriteInput("features.json", data, size);
  headclone::DetectedFeatures features;
  (void)headclone::ReadFeaturesJson(path, generic, &features);
  return 0;
}
