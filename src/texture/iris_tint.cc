#include "texture/iris_tint.h"

#include <algorithm>
#include <vector>

namespace headclone {
namespace {

// The generic eye texture's iris lies between these luminances: its pupil is 0.03, its sclera
// 0.9, its pink rim 0.69, and the darkest iris texel (the limbal ring) about 0.15.
constexpr double kIrisDarkest = 0.08, kIrisBrightest = 0.6;

}  // namespace

int TintIris(const Eigen::Vector3d& rgb, Image* t) {
  if (t->empty() || t->channels < 3) return 0;
  std::vector<int> iris;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int y = 0; y < t->height; ++y)
    for (int x = 0; x < t->width; ++x) {
      const double lum = 0.299 * t->at(x, y, 0) + 0.587 * t->at(x, y, 1) + 0.114 * t->at(x, y, 2);
      if (lum < kIrisDarkest || lum > kIrisBrightest) continue;
      iris.push_back(y * t->width + x);
      for (int c = 0; c < 3; ++c) mean(c) += t->at(x, y, c);
    }
  if (iris.empty()) return 0;
  mean /= iris.size();
  for (int c = 0; c < 3; ++c) {
    if (mean(c) <= 0) continue;
    const float gain = static_cast<float>(rgb(c) / mean(c));
    for (int i : iris) {
      float& v = t->at(i % t->width, i / t->width, c);
      v = std::clamp(v * gain, 0.0f, 1.0f);
    }
  }
  return static_cast<int>(iris.size());
}

}  // namespace headclone
