#pragma once
// How closely one image shows another over a region (a clone's unlit re-render against the
// photo it was textured from): peak signal-to-noise ratio and structural similarity.

#include "core/image.h"

namespace headclone {

struct ImageFidelity {
  /// cv::PSNR of the RGB values (peak 1) over the mask's pixels, dB; identical pixels give
  /// cv::PSNR's ceiling, 20 log10(1 / DBL_EPSILON) = 313 dB.
  double psnr_db = 0;
  /// Mean SSIM (cv::quality::QualitySSIM: 11x11 Gaussian windows, sigma 1.5, Wang et al. 2004)
  /// of the luminance (0.299 R + 0.587 G + 0.114 B) over the pixels whose window lies inside the
  /// mask and the image.
  double ssim = 0;
  int pixels = 0;  ///< pixels where the mask exceeds 0.5
};

/// `a` against `b` (same size; grey is replicated, alpha ignored) over the pixels where `mask`
/// (one channel, same size) exceeds 0.5. All zero when the sizes differ or the mask is empty.
ImageFidelity CompareImages(const Image& a, const Image& b, const Image& mask);

}  // namespace headclone
