// REDUCE and EXPAND on a window of columns, with core/pyramid.cc's arithmetic: the same taps in
// the same order, each output sample accumulated from zero, horizontal pass first.
#include "texture/column_pyramid.h"

#include <algorithm>
#include <array>
#include <cassert>

#include <tbb/parallel_for.h>

#include "core/pyramid.h"

namespace headclone::mosaic {
namespace {

// Reflect-101: f(-1) = f(1), f(n) = f(n - 2).
int Reflect(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
  return i;
}

// The taps of output sample i along an axis n_in long: reduce out[i] = sum_m k[m] in[2i + m],
// expand out[i] = 2 sum_m k[m] in[(i - m) / 2] over the m with i - m even, m = -2..2 in order.
struct Taps {
  int n = 0;
  int src[5];
  float weight[5];
};
Taps TapsOf(int i, bool reduce, int n_in, const std::array<float, 5>& k) {
  Taps t;
  for (int m = -2; m <= 2; ++m) {
    int src;
    if (reduce) {
      src = 2 * i + m;
    } else {
      if ((i - m) % 2 != 0) continue;
      src = (i - m) / 2;
    }
    t.src[t.n] = Reflect(src, n_in);
    t.weight[t.n] = reduce ? k[m + 2] : 2.f * k[m + 2];
    ++t.n;
  }
  return t;
}

// The horizontal pass: columns `out` of a level n_out wide from `in`'s window (a column outside
// it is zero with zero_outside, and must not be read otherwise).
ColumnWindow PassX(const ColumnWindow& in, bool reduce, int n_out, const Columns& out,
                   [[maybe_unused]] bool zero_outside) {
  const auto k = PyramidKernel(0.4);
  const int ch = in.image.channels, h = in.image.height;
  std::vector<Taps> taps(out.size());
  for (int i = out.lo; i <= out.hi; ++i) {
    Taps t = TapsOf(i, reduce, in.full_width, k);
    Taps kept;  // window-relative sources
    for (int j = 0; j < t.n; ++j) {
      if (!in.window.contains(t.src[j])) {
        assert(zero_outside);
        continue;
      }
      kept.src[kept.n] = t.src[j] - in.window.lo;
      kept.weight[kept.n++] = t.weight[j];
    }
    taps[i - out.lo] = kept;
  }
  ColumnWindow o{n_out, out, Image(out.size(), h, ch)};
  const int w = o.image.width, w_in = in.image.width;
  auto rows = [&](auto channels) {
    constexpr int kC = decltype(channels)::value;
    tbb::parallel_for(0, h, [&](int y) {
      const float* row = in.image.pixels.data() + static_cast<size_t>(y) * w_in * kC;
      float* p = o.image.pixels.data() + static_cast<size_t>(y) * w * kC;
      for (int i = 0; i < w; ++i, p += kC) {
        const Taps& t = taps[i];
        // The tap count a constant where it is one of REDUCE's (5) or EXPAND's (2, 3): the
        // compiler unrolls the taps.
        auto add = [&](auto count) {
          constexpr int kN = decltype(count)::value;
          for (int j = 0; j < kN; ++j) {
            const float* s = row + static_cast<size_t>(t.src[j]) * kC;
            const float wt = t.weight[j];
            for (int c = 0; c < kC; ++c) p[c] += wt * s[c];
          }
        };
        if (t.n == 5)
          add(std::integral_constant<int, 5>());
        else if (t.n == 3)
          add(std::integral_constant<int, 3>());
        else if (t.n == 2)
          add(std::integral_constant<int, 2>());
        else
          for (int j = 0; j < t.n; ++j) {
            const float* s = row + static_cast<size_t>(t.src[j]) * kC;
            const float wt = t.weight[j];
            for (int c = 0; c < kC; ++c) p[c] += wt * s[c];
          }
      }
    });
  };
  if (ch == 3)
    rows(std::integral_constant<int, 3>());
  else
    rows(std::integral_constant<int, 1>());
  return o;
}

// The vertical pass: every column of `in`'s window, n_out rows.
ColumnWindow PassY(const ColumnWindow& in, bool reduce, int n_out) {
  const auto k = PyramidKernel(0.4);
  ColumnWindow o{in.full_width, in.window, Image(in.image.width, n_out, in.image.channels)};
  const size_t stride = static_cast<size_t>(in.image.width) * in.image.channels;
  tbb::parallel_for(0, n_out, [&](int i) {
    const Taps t = TapsOf(i, reduce, in.image.height, k);
    float* p = o.image.pixels.data() + i * stride;
    for (int j = 0; j < t.n; ++j) {
      const float* s = in.image.pixels.data() + static_cast<size_t>(t.src[j]) * stride;
      const float wt = t.weight[j];
      for (size_t q = 0; q < stride; ++q) p[q] += wt * s[q];
    }
  });
  return o;
}

}  // namespace

Columns Columns::Hull(const Columns& o) const {
  if (empty()) return o;
  if (o.empty()) return *this;
  return {std::min(lo, o.lo), std::max(hi, o.hi)};
}

Columns SourceColumns(const Columns& out, bool reduce, int n_in, int n_out) {
  const auto k = PyramidKernel(0.4);
  Columns c;
  for (int i = std::max(0, out.lo); i <= std::min(n_out - 1, out.hi); ++i) {
    const Taps t = TapsOf(i, reduce, n_in, k);
    for (int j = 0; j < t.n; ++j) c = c.Hull({t.src[j], t.src[j]});
  }
  return c;
}

Columns ReachedColumns(const Columns& in, bool reduce, int n_in, int n_out) {
  const auto k = PyramidKernel(0.4);
  Columns c;
  for (int i = 0; i < n_out; ++i) {
    const Taps t = TapsOf(i, reduce, n_in, k);
    for (int j = 0; j < t.n; ++j)
      if (in.contains(t.src[j])) c = c.Hull({i, i});
  }
  return c;
}

ColumnWindow ReduceColumns(const ColumnWindow& in, const Columns& out, bool zero_outside) {
  const ColumnWindow h = PassX(in, true, (in.full_width + 1) / 2, out, zero_outside);
  return PassY(h, true, (in.image.height + 1) / 2);
}

ColumnWindow ExpandColumns(const ColumnWindow& in, int width, int height, const Columns& out) {
  const ColumnWindow h = PassX(in, false, width, out, false);
  return PassY(h, false, height);
}

}  // namespace headclone::mosaic
