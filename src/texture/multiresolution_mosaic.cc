// The multiresolution spline (Burt & Adelson 1983; core/pyramid.h, a = 0.4) that merges the
// three pieces' sources along the feature lines: each source's Laplacian pyramid weighted by the
// Gaussian pyramid of its region, summed per level and collapsed.
#include <algorithm>

#include <tbb/parallel_for.h>

#include "core/pyramid.h"
#include "texture/mosaic.h"

namespace headclone::mosaic {

Image MergeMosaic(const std::array<Image, 3>& src, const MosaicLayout& layout, int levels) {
  const int N = layout.n;
  // Region masks along the feature lines.
  std::array<Image, 3> region;
  for (int k = 0; k < 3; ++k) region[k] = Image(N, N, 1, 0.f);
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < N; ++i) {
      const double s = layout.TexelS(i);
      const int k = s > layout.line_x[0][j]    ? kLeftPiece
                    : s < -layout.line_x[1][j] ? kRightPiece
                                               : kFrontPiece;
      region[k].at(i, j, 0) = 1.f;
    }
  }
  if (levels == 0)
    for (int n = N; n > 16; n = (n + 1) / 2) ++levels;
  // The spline sum_k G(region_k) L(source_k), per level, is computed as
  // front + collapse(sum over the side pieces of G(region_k) L(source_k - front)): the regions'
  // Gaussian pyramids sum to one and the pyramids are linear, so two pyramids do the work of
  // three.
  std::array<std::vector<Image>, 2> weighted;
  tbb::parallel_for(0, 2, [&](int q) {
    const int k = q == 0 ? kLeftPiece : kRightPiece;
    Image difference = src[k];
    for (size_t p = 0; p < difference.pixels.size(); ++p)
      difference.pixels[p] -= src[kFrontPiece].pixels[p];
    weighted[q] = LaplacianPyramid(std::move(difference), levels + 1);
    const std::vector<Image> G = GaussianPyramid(std::move(region[k]), levels + 1);
    for (size_t l = 0; l < weighted[q].size(); ++l)
      for (size_t p = 0; p < weighted[q][l].pixels.size(); ++p)
        weighted[q][l].pixels[p] *= G[l].pixels[p / 3];
  });
  for (size_t l = 0; l < weighted[0].size(); ++l)
    for (size_t p = 0; p < weighted[0][l].pixels.size(); ++p)
      weighted[0][l].pixels[p] += weighted[1][l].pixels[p];
  Image image = CollapseLaplacian(weighted[0]);
  for (size_t p = 0; p < image.pixels.size(); ++p)
    image.pixels[p] = std::clamp(image.pixels[p] + src[kFrontPiece].pixels[p], 0.f, 1.f);
  return image;
}

}  // namespace headclone::mosaic
