// Where a photo shows the subject: its silhouette rows and, for renders of an open scan, the
// render's own coverage, eroded so that the anti-aliased backdrop colour along the edge is
// dropped.
#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "texture/mosaic.h"

namespace headclone::mosaic {
namespace {

// Silhouette mask of a photo from per-row extents, eroded by `erosion` pixels.
Mask RowMask(int w, int h, const std::vector<int>& lo, const std::vector<int>& hi, double erosion) {
  Mask m(w, h);
  const int e = static_cast<int>(std::ceil(erosion));
  const int rows = std::min({h, static_cast<int>(lo.size()), static_cast<int>(hi.size())});
  for (int v = e; v + e < rows; ++v) {
    int a = -1, b = -1;
    for (int k = -e; k <= e; ++k) {  // erode vertically: the row extent must hold above and below
      if (lo[v + k] < 0 || hi[v + k] < 0) {
        a = -1;
        break;
      }
      a = std::max(a, lo[v + k]);
      b = b < 0 ? hi[v + k] : std::min(b, hi[v + k]);
    }
    if (a < 0) continue;
    for (int u = std::max(0, a + e); u <= std::min(w - 1, b - e); ++u) m.at(u, v) = 1;
  }
  return m;
}

// Clears the mask where `coverage` (when given) does not show the subject within `erosion`
// pixels.
void IntersectCoverage(const Image& coverage, double erosion, Mask* mask) {
  if (coverage.empty() || coverage.width != mask->width || coverage.height != mask->height) return;
  const int e = static_cast<int>(std::ceil(erosion));
  const int w = mask->width, h = mask->height;
  // Erosion as two passes (rows, then columns) of a window of 2e + 1 pixels clipped to the image,
  // each from running counts of the pixels that do not show the subject.
  std::vector<char> rows(static_cast<size_t>(w) * h);
  tbb::parallel_for(0, h, [&](int v) {
    std::vector<int> missing(w + 1, 0);  // missing[u]: pixels before u that do not show it
    for (int u = 0; u < w; ++u) missing[u + 1] = missing[u] + (coverage.at(u, v, 0) < 0.5f);
    for (int u = 0; u < w; ++u)
      rows[static_cast<size_t>(v) * w + u] =
          missing[std::min(w, u + e + 1)] == missing[std::max(0, u - e)];
  });
  // Per column, the rows (after the first pass) that do not show it, counted from the top.
  std::vector<int> missing(static_cast<size_t>(h + 1) * w, 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      missing[static_cast<size_t>(v + 1) * w + u] =
          missing[static_cast<size_t>(v) * w + u] + !rows[static_cast<size_t>(v) * w + u];
  tbb::parallel_for(0, h, [&](int v) {
    const size_t below = static_cast<size_t>(std::min(h, v + e + 1)) * w;
    const size_t above = static_cast<size_t>(std::max(0, v - e)) * w;
    for (int u = 0; u < w; ++u)
      if (missing[below + u] != missing[above + u]) mask->at(u, v) = 0;
  });
}

}  // namespace

Mask SilhouetteMask(const Image& photo, const std::vector<int>& lo, const std::vector<int>& hi,
                    const Image& coverage, double erosion) {
  Mask mask = RowMask(photo.width, photo.height, lo, hi, erosion);
  IntersectCoverage(coverage, erosion, &mask);
  return mask;
}

}  // namespace headclone::mosaic
