#include "textures.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "head_math.h"

namespace headclone::head_builder {

Image MakeEyeTexture() {
  const int n = 256;
  Image img(n, n, 3);
  const double iris = Deg(27.6), pupil = Deg(10.5);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double u = (x + 0.5) / n - 0.5, v = 0.5 - (y + 0.5) / n;  // v up
      const double rho = std::hypot(u, v);
      const double polar = kPi * std::pow(2 * rho, 2);
      const double az = std::atan2(v, u);
      Eigen::Vector3d c;
      if (polar < pupil) {
        c = {0.03, 0.03, 0.035};
      } else if (polar < iris) {
        const double t = (polar - pupil) / (iris - pupil);
        const double streak = 0.5 + 0.5 * std::sin(37 * az) * std::sin(11 * az + 3 * t);
        const Eigen::Vector3d inner(0.42, 0.33, 0.20), outer(0.25, 0.38, 0.48);
        c = (1 - t) * inner + t * outer;
        c *= 0.85 + 0.25 * streak;
        if (t > 0.88) c *= 0.6;  // limbal ring
      } else {
        const double pink = Smoothstep(Deg(60), Deg(110), polar);
        c = Eigen::Vector3d(0.93, 0.91, 0.88) * (1 - pink) +
            Eigen::Vector3d(0.85, 0.62, 0.6) * pink;
      }
      for (int k = 0; k < 3; ++k) img.at(x, y, k) = static_cast<float>(std::clamp(c[k], 0.0, 1.0));
    }
  }
  return img;
}

Image MakeTeethTexture() {
  const int w = 512, h = 128;
  Image img(w, h, 3);
  // Tooth widths across the arch (mm): premolars, canine, lateral and central incisors, mirrored.
  const std::vector<double> widths = {7.0, 7.0, 7.5, 6.5, 8.5, 8.5, 6.5, 7.5, 7.0, 7.0};
  double total = 0;
  for (double d : widths) total += d;
  std::vector<double> edges = {0.0};
  for (double d : widths) edges.push_back(edges.back() + d / total);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double u = (x + 0.5) / w, v = 1.0 - (y + 0.5) / h;  // v up
      Eigen::Vector3d c(0.92, 0.89, 0.80);
      if (v > 0.5) {
        double gap = 1.0;
        for (double e : edges) gap = std::min(gap, std::abs(u - e));
        c *= 0.55 + 0.45 * Smoothstep(0.0, 0.006, gap);
      } else {
        c *= 0.8;
      }
      for (int k = 0; k < 3; ++k) img.at(x, y, k) = static_cast<float>(c[k]);
    }
  }
  return img;
}

}  // namespace headclone::head_builder
