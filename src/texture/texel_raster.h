#pragma once
// Texel-level helpers shared by the texture steps (mosaic.h): triangle rasterization in bands of
// rows, bilinear RGB sampling and luminance. Internal to the texture module.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "core/image.h"

namespace headclone::mosaic {

/// One axis of a bilinear sample at x of an image n pixels long (pixel centres at integer + 0.5,
/// clamped at the borders): the two pixels and the second one's weight.
struct SampleTap {
  int i0, i1;
  float a;
};
inline SampleTap SampleAxis(double x, int n) {
  const double f = std::clamp(x - 0.5, 0.0, static_cast<double>(n - 1));
  const int i0 = static_cast<int>(f);
  return {i0, std::min(i0 + 1, n - 1), static_cast<float>(f - i0)};
}

/// Bilinear RGB sample from the taps of its column and row.
inline void SampleRgb(const Image& im, const SampleTap& tx, const SampleTap& ty, float* out) {
  const int ch = im.channels;
  const float* r0 = &im.pixels[static_cast<size_t>(ty.i0) * im.width * ch];
  const float* r1 = &im.pixels[static_cast<size_t>(ty.i1) * im.width * ch];
  const float* p00 = r0 + static_cast<size_t>(tx.i0) * ch;
  const float* p01 = r0 + static_cast<size_t>(tx.i1) * ch;
  const float* p10 = r1 + static_cast<size_t>(tx.i0) * ch;
  const float* p11 = r1 + static_cast<size_t>(tx.i1) * ch;
  for (int c = 0; c < 3; ++c) {
    const float top = p00[c] + tx.a * (p01[c] - p00[c]);
    const float bot = p10[c] + tx.a * (p11[c] - p10[c]);
    out[c] = top + ty.a * (bot - top);
  }
}

/// Bilinear RGB sample at (x, y).
inline void SampleRgb(const Image& im, double x, double y, float* out) {
  SampleRgb(im, SampleAxis(x, im.width), SampleAxis(y, im.height), out);
}

/// The rows a triangle q (texel units) can reach in a raster of n rows: [*row0, *row1] (empty
/// when *row0 > *row1).
inline void TriangleRows(const std::array<Eigen::Vector2d, 3>& q, int n, int* row0, int* row1) {
  *row0 = std::max(0, static_cast<int>(std::floor(std::min({q[0].y(), q[1].y(), q[2].y()}))));
  *row1 = std::min(n - 1, static_cast<int>(std::ceil(std::max({q[0].y(), q[1].y(), q[2].y()}))));
}

/// Calls fn(x, y, b) for every texel of rows [row_begin, row_end) whose centre lies inside the
/// triangle q (texel units), b the centre's barycentric weights of q[0], q[1], q[2]. A centre is
/// inside when no weight is negative; the weights' signs are their edge functions' against the
/// area's (the edge functions of texel centres are never so small that the division would
/// round them to zero), so the divisions are made for the texels inside only.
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
  // Edge m runs from a = q[(m + 1) % 3] to b = q[(m + 2) % 3]: (b - a) x (c - a).
  double ax[3], ay[3], dx[3], dy[3];
  for (int m = 0; m < 3; ++m) {
    const Eigen::Vector2d& a = q[(m + 1) % 3];
    const Eigen::Vector2d& b = q[(m + 2) % 3];
    ax[m] = a.x(), ay[m] = a.y(), dx[m] = b.x() - a.x(), dy[m] = b.y() - a.y();
  }
  const bool positive = area > 0;
  for (int y = y0; y <= y1; ++y) {
    const double cy = y + 0.5;
    for (int x = x0; x <= x1; ++x) {
      const double cx = x + 0.5;
      double e[3];
      bool inside = true;
      for (int m = 0; m < 3; ++m) {
        e[m] = dx[m] * (cy - ay[m]) - dy[m] * (cx - ax[m]);
        inside = inside && (positive ? !(e[m] < 0) : !(e[m] > 0));
      }
      if (!inside) continue;
      fn(x, y, Eigen::Vector3d(e[0] / area, e[1] / area, e[2] / area));
    }
  }
}

/// Bands of rows for rasterizing many triangles in parallel: each band draws every triangle in
/// order, so a texel two triangles cover gets what one pass in that order would give it.
constexpr int kBandRows = 32;
inline int Bands(int n) { return (n + kBandRows - 1) / kBandRows; }

/// Per band of an n-row raster, the triangles that reach its rows (indices 0..count-1, in
/// order); q(i) gives triangle i in texel units.
template <class Q>
std::vector<std::vector<int>> TrianglesPerBand(size_t count, int n, Q&& q) {
  std::vector<std::vector<int>> bands(Bands(n));
  for (size_t i = 0; i < count; ++i) {
    int row0, row1;
    TriangleRows(q(i), n, &row0, &row1);
    for (int b = row0 / kBandRows; row0 <= row1 && b <= row1 / kBandRows; ++b)
      bands[b].push_back(static_cast<int>(i));
  }
  return bands;
}

inline float Luma(const Image& im, int x, int y) {
  return 0.299f * im.at(x, y, 0) + 0.587f * im.at(x, y, 1) + 0.114f * im.at(x, y, 2);
}

}  // namespace headclone::mosaic
