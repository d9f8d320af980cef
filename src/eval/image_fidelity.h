#pragma once
// How closely one image shows another over a region (a clone's unlit re-render against the
// photo it was textured from): peak signal-to-noise ratio and structural similarity.

#include "core/image.h"

namespace headclone {

/// Peak signal-to-noise ratio (dB, peak 1) and mean SSIM (8x8 windows on luminance) of `a`
/// against `b` over the pixels where `mask` (one channel) exceeds 0.5.
struct ImageFidelity {
  double psnr_db = 0, ssim = 0;
  int pixels = 0;
};
ImageFidelity CompareImages(const Image& a, const Image& b, const Image& mask);

}  // namespace headclone
