#include "eval/image_fidelity.h"

#include <algorithm>
#include <cmath>

namespace headclone {
namespace {

float Luma(const Image& im, int x, int y) {
  return 0.299f * im.at(x, y, 0) + 0.587f * im.at(x, y, 1) + 0.114f * im.at(x, y, 2);
}

}  // namespace

ImageFidelity CompareImages(const Image& a, const Image& b, const Image& mask) {
  ImageFidelity out;
  if (a.width != b.width || a.height != b.height || mask.width != a.width ||
      mask.height != a.height)
    return out;
  double se = 0;
  long n = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      if (mask.at(x, y, 0) <= 0.5f) continue;
      for (int c = 0; c < 3; ++c) {
        const double d =
            a.at(x, y, std::min(c, a.channels - 1)) - b.at(x, y, std::min(c, b.channels - 1));
        se += d * d;
      }
      ++n;
    }
  }
  out.pixels = static_cast<int>(n);
  if (n == 0) return out;
  const double mse = se / (3.0 * n);
  out.psnr_db = mse > 0 ? 10 * std::log10(1.0 / mse) : 99.0;
  // SSIM over 8x8 windows (stride 4) that lie inside the mask.
  const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  double ssim = 0;
  int windows = 0;
  for (int y = 0; y + 8 <= a.height; y += 4) {
    for (int x = 0; x + 8 <= a.width; x += 4) {
      bool inside = true;
      for (int yy = y; yy < y + 8 && inside; ++yy)
        for (int xx = x; xx < x + 8 && inside; ++xx) inside = mask.at(xx, yy, 0) > 0.5f;
      if (!inside) continue;
      double ma = 0, mb = 0, va = 0, vb = 0, cov = 0;
      for (int yy = y; yy < y + 8; ++yy)
        for (int xx = x; xx < x + 8; ++xx) ma += Luma(a, xx, yy), mb += Luma(b, xx, yy);
      ma /= 64, mb /= 64;
      for (int yy = y; yy < y + 8; ++yy) {
        for (int xx = x; xx < x + 8; ++xx) {
          const double da = Luma(a, xx, yy) - ma, db = Luma(b, xx, yy) - mb;
          va += da * da, vb += db * db, cov += da * db;
        }
      }
      va /= 63, vb /= 63, cov /= 63;
      ssim += ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
      ++windows;
    }
  }
  out.ssim = windows > 0 ? ssim / windows : 0;
  return out;
}

}  // namespace headclone
