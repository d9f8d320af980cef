// The multiresolution spline (Burt & Adelson 1983; core/pyramid.h, a = 0.4) that merges the
// three pieces' sources along the feature lines: each source's Laplacian pyramid weighted by the
// Gaussian pyramid of its region, summed per level and collapsed.
//
// The spline sum_k G(region_k) L(source_k), per level, is computed as front + collapse(sum over
// the side pieces of G(region_k) L(source_k - front)): the regions' Gaussian pyramids sum to one
// and the pyramids are linear, so two pyramids do the work of three. A side piece's product is
// zero where its region's Gaussian level is, so its pyramids are made only on the columns that
// region reaches at each level and on those these read (column_pyramid.h: the same values as
// whole-image pyramids there). The sum is then collapsed over whole levels.
#include <algorithm>

#include <tbb/parallel_for.h>

#include "core/pyramid.h"
#include "texture/column_pyramid.h"
#include "texture/mosaic.h"

namespace headclone::mosaic {
namespace {

// A side piece's region (1 where a texel lies beyond its seam, else 0) on the columns it has,
// and its Gaussian pyramid on the columns each level reaches (zero beyond them). sizes: the
// levels' widths (= heights).
std::vector<ColumnWindow> RegionPyramid(int k, const MosaicLayout& layout,
                                        const std::vector<int>& sizes) {
  const int N = layout.n;
  // Per row, the region's columns [lo, hi]: the left piece's beyond s = line_x, the right's before
  // s = -line_x (and not the left's). TexelS grows with the column, so each is a suffix or a
  // prefix, found by bisection on the same comparisons.
  auto first = [&](auto beyond) {  // the first column where beyond(s) holds, for a suffix
    int lo = 0, hi = N;
    while (lo < hi) {
      const int mid = (lo + hi) / 2;
      if (beyond(layout.TexelS(mid)))
        hi = mid;
      else
        lo = mid + 1;
    }
    return lo;
  };
  std::vector<Columns> rows(N);
  Columns columns;
  for (int j = 0; j < N; ++j) {
    const double left = layout.line_x[0][j], right = -layout.line_x[1][j];
    const int left_from = first([&](double s) { return s > left; });
    if (k == kLeftPiece) {
      rows[j] = {left_from, N - 1};
    } else {
      rows[j] = {0, std::min(left_from, first([&](double s) { return !(s < right); })) - 1};
    }
    columns = columns.Hull(rows[j]);
  }
  std::vector<ColumnWindow> G;
  if (columns.empty()) return G;
  G.push_back({N, columns, Image(columns.size(), N, 1, 0.f)});
  tbb::parallel_for(0, N, [&](int j) {
    for (int i = rows[j].lo; i <= rows[j].hi; ++i) G[0].image.at(i - columns.lo, j, 0) = 1.f;
  });
  for (size_t l = 1; l < sizes.size(); ++l) {
    const Columns reached = ReachedColumns(G.back().window, true, sizes[l - 1], sizes[l]);
    G.push_back(ReduceColumns(G.back(), reached, true));
  }
  return G;
}

// G(region_k) L(source_k - front) per level on the columns G(region_k) covers: `region` from
// RegionPyramid; `source` is consumed.
std::vector<ColumnWindow> WeightedLaplacian(Image source, const Image& front,
                                            const std::vector<ColumnWindow>& region,
                                            const std::vector<int>& sizes) {
  const int top = static_cast<int>(sizes.size()) - 1;
  // The columns of each Gaussian level of the difference that the Laplacian levels on the
  // regions' columns read, from the top down.
  std::vector<Columns> need(sizes.size());
  for (int l = top; l >= 0; --l) {
    need[l] = region[l].window;
    if (l > 0)
      need[l] = need[l].Hull(SourceColumns(region[l - 1].window, false, sizes[l], sizes[l - 1]));
    if (l < top) need[l] = need[l].Hull(SourceColumns(need[l + 1], true, sizes[l], sizes[l + 1]));
  }
  const int N = sizes[0];
  std::vector<ColumnWindow> G;
  G.push_back({N, need[0], Image(need[0].size(), N, 3)});
  tbb::parallel_for(0, N, [&](int j) {
    for (int i = need[0].lo; i <= need[0].hi; ++i)
      for (int c = 0; c < 3; ++c)
        G[0].image.at(i - need[0].lo, j, c) = source.at(i, j, c) - front.at(i, j, c);
  });
  source = Image();
  for (int l = 1; l <= top; ++l) G.push_back(ReduceColumns(G.back(), need[l]));
  // L_l = G_l - EXPAND(G_{l+1}) on the region's columns, times the region's level.
  std::vector<ColumnWindow> weighted(sizes.size());
  for (int l = 0; l <= top; ++l) {
    const Columns& cols = region[l].window;
    const int n = sizes[l];
    ColumnWindow w{n, cols, Image(cols.size(), n, 3)};
    ColumnWindow e;
    if (l < top) e = ExpandColumns(G[l + 1], n, n, cols);
    tbb::parallel_for(0, n, [&](int j) {
      for (int i = cols.lo; i <= cols.hi; ++i) {
        const float* g = G[l].at(i, j);
        const float m = *region[l].at(i, j);
        float* o = &w.image.at(i - cols.lo, j, 0);
        for (int c = 0; c < 3; ++c) o[c] = (l < top ? g[c] - e.at(i, j)[c] : g[c]) * m;
      }
    });
    weighted[l] = std::move(w);
    G[l] = ColumnWindow();
  }
  return weighted;
}

// s += the side pieces' weighted level (where both cover a texel: their sum first).
void AddLevel(const std::vector<const ColumnWindow*>& weighted, Image* s) {
  tbb::parallel_for(0, s->height, [&](int j) {
    for (size_t q = 0; q < weighted.size(); ++q) {
      const ColumnWindow& w = *weighted[q];
      const ColumnWindow* other = q + 1 < weighted.size() ? weighted[q + 1] : nullptr;
      const ColumnWindow* before = q > 0 ? weighted[q - 1] : nullptr;
      float* o = &s->at(0, j, 0);
      for (int i = w.window.lo; i <= w.window.hi; ++i) {
        if (before && before->window.contains(i)) continue;  // added with `before`
        const float* v = w.at(i, j);
        if (other && other->window.contains(i)) {
          const float* u = other->at(i, j);
          for (int c = 0; c < 3; ++c) o[3 * i + c] += v[c] + u[c];
        } else {
          for (int c = 0; c < 3; ++c) o[3 * i + c] += v[c];
        }
      }
    }
  });
}

}  // namespace

Image MergeMosaic(std::array<Image, 3> src, const MosaicLayout& layout, int levels) {
  const int N = layout.n;
  if (levels == 0)
    for (int n = N; n > 16; n = (n + 1) / 2) ++levels;
  std::vector<int> sizes = {N};  // GaussianPyramid's levels: levels + 1, down to 1 pixel
  while (static_cast<int>(sizes.size()) < levels + 1 && sizes.back() > 1)
    sizes.push_back((sizes.back() + 1) / 2);
  std::vector<std::vector<ColumnWindow>> weighted;
  for (int k : {kLeftPiece, kRightPiece}) {
    const std::vector<ColumnWindow> region = RegionPyramid(k, layout, sizes);
    if (region.empty()) continue;  // the product is zero throughout
    weighted.push_back(WeightedLaplacian(std::move(src[k]), src[kFrontPiece], region, sizes));
  }
  // Collapse: S_top = W_top, S_l = EXPAND(S_{l+1}) + W_l, then the front added and clamped.
  Image s;
  for (int l = static_cast<int>(sizes.size()) - 1; l >= 0; --l) {
    if (l + 1 == static_cast<int>(sizes.size())) {
      s = Image(sizes[l], sizes[l], 3);
    } else {
      const ColumnWindow coarse{s.width, {0, s.width - 1}, std::move(s)};
      s = ExpandColumns(coarse, sizes[l], sizes[l], {0, sizes[l] - 1}).image;
    }
    std::vector<const ColumnWindow*> level;
    for (const auto& w : weighted) level.push_back(&w[l]);
    AddLevel(level, &s);
  }
  const Image& front = src[kFrontPiece];
  for (size_t p = 0; p < s.pixels.size(); ++p)
    s.pixels[p] = std::clamp(s.pixels[p] + front.pixels[p], 0.f, 1.f);
  return s;
}

}  // namespace headclone::mosaic
