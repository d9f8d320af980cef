#pragma once
// Burt & Adelson Gaussian and Laplacian pyramids with the 5-tap generating kernel
// [c, b, a, b, c], b = 1/4, c = 1/4 - a/2 (paper: a = 0.4; ALGORITHMS.md section 2). Borders
// reflect without repeating the edge sample (reflect-101). Sizes: REDUCE n -> ceil(n/2); EXPAND
// goes to the finer level's stored size. Shared by the snakes' multiresolution edges and the
// texture mosaic.

#include <array>
#include <vector>

#include "core/image.h"

namespace headclone {

/// The 1D generating kernel for parameter `a` (sums to 1, equal contribution).
std::array<float, 5> PyramidKernel(double a = 0.4);

/// REDUCE: low-pass and subsample by 2 (ceil(w/2) x ceil(h/2)).
Image Reduce(const Image& image, double a = 0.4);

/// EXPAND to exactly width x height (the finer level's size).
Image Expand(const Image& image, int width, int height, double a = 0.4);

/// G_0 = image, G_l = REDUCE(G_{l-1}); `levels` levels in all (stops early at 1 pixel). The
/// pyramids take the image by value: pass an image that is not needed any more with std::move.
std::vector<Image> GaussianPyramid(Image image, int levels, double a = 0.4);

/// L_l = G_l - EXPAND(G_{l+1}), L_top = G_top.
std::vector<Image> LaplacianPyramid(Image image, int levels, double a = 0.4);

/// S_top = L_top, S_l = L_l + EXPAND(S_{l+1}); returns S_0 (exact inverse of LaplacianPyramid).
Image CollapseLaplacian(const std::vector<Image>& laplacian, double a = 0.4);

}  // namespace headclone
