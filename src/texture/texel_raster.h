#pragma once
// Texel-level helpers shared by the texture steps (mosaic.h): triangle rasterization in bands of
// rows, bilinear RGB sampling and luminance. Internal to the texture module.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "core/image.h"

namespace headclone::mosaic {

/// Bilinear RGB sample (pixel centres at integer + 0.5, clamped at the borders).
inline void SampleRgb(const Image& im, double x, double y, float* out) {
  const double fx = std::clamp(x - 0.5, 0.0, static_cast<double>(im.width - 1));
  const double fy = std::clamp(y - 0.5, 0.0, static_cast<double>(im.height - 1));
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const int x1 = std::min(x0 + 1, im.width - 1), y1 = std::min(y0 + 1, im.height - 1);
  const float ax = static_cast<float>(fx - x0), ay = static_cast<float>(fy - y0);
  const int ch = im.channels;
  const float* p00 = &im.pixels[(static_cast<size_t>(y0) * im.width + x0) * ch];
  const float* p01 = &im.pixels[(static_cast<size_t>(y0) * im.width + x1) * ch];
  const float* p10 = &im.pixels[(static_cast<size_t>(y1) * im.width + x0) * ch];
  const float* p11 = &im.pixels[(static_cast<size_t>(y1) * im.width + x1) * ch];
  for (int c = 0; c < 3; ++c) {
    const float top = p00[c] + ax * (p01[c] - p00[c]);
    const float bot = p10[c] + ax * (p11[c] - p10[c]);
    out[c] = top + ay * (bot - top);
  }
}

/// Calls fn(x, y, b) for every texel of rows [row_begin, row_end) whose centre lies inside the
/// triangle q (texel units), b the centre's barycentric weights of q[0], q[1], q[2].
template <class Fn>
void RasterizeTriangle(const std::array<Eigen::Vector2d, 3>& q, int n, Fn&& fn, int row_begin = 0,
                       int row_end = std::numeric_limits<int>::max()) {
  const double area = (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
  if (std::abs(area) < 1e-12) return;
  const int x0 =
      std::max(0, static_cast<int>(std::floor(std::min({q[0].x(), q[1].x(), q[2].x()}))));
  const int x1 =
      std::min(n - 1, static_cast<int>(std::ceil(std::max({q[0].x(), q[1].x(), q[2].x()}))));
  const int y0 =
      std::max(row_begin, static_cast<int>(std::floor(std::min({q[0].y(), q[1].y(), q[2].y()}))));
  const int y1 = std::min(std::min(n, row_end) - 1,
                          static_cast<int>(std::ceil(std::max({q[0].y(), q[1].y(), q[2].y()}))));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d c(x + 0.5, y + 0.5);
      auto edge = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x()) / area;
      };
      const Eigen::Vector3d b(edge(q[1], q[2]), edge(q[2], q[0]), edge(q[0], q[1]));
      if (b.minCoeff() < 0) continue;
      fn(x, y, b);
    }
  }
}

/// Bands of rows for rasterizing many triangles in parallel: each band draws every triangle in
/// order, so a texel two triangles cover gets what one pass in that order would give it.
constexpr int kBandRows = 32;
inline int Bands(int n) { return (n + kBandRows - 1) / kBandRows; }

inline float Luma(const Image& im, int x, int y) {
  return 0.299f * im.at(x, y, 0) + 0.587f * im.at(x, y, 1) + 0.114f * im.at(x, y, 2);
}

}  // namespace headclone::mosaic
