#include "core/pyramid.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <type_traits>

namespace headclone {

namespace {
// Reflect-101: f(-1) = f(1), f(n) = f(n - 2).
inline int Reflect(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
  return i;
}

// Separable pass along x (horizontal) or y, producing `out_n` samples along that axis.
// reduce: out[i] = sum_m k[m] in[2i + m]; expand: out[i] = 2 sum_m k[m] in[(i - m) / 2] (integer).
// The taps of every output index are listed once; the inner loops then run over contiguous
// memory (a whole row along y, the channels along x).
Image Pass(const Image& in, bool along_x, bool reduce, int out_n, const std::array<float, 5>& k) {
  const int w = along_x ? out_n : in.width, h = along_x ? in.height : out_n;
  const int n_in = along_x ? in.width : in.height;
  const int ch = in.channels;
  struct Taps {
    int n = 0;
    int src[5];
    float weight[5];
  };
  std::vector<Taps> taps(out_n);
  for (int i = 0; i < out_n; ++i) {
    for (int m = -2; m <= 2; ++m) {
      int src;
      if (reduce) {
        src = 2 * i + m;
      } else {
        if ((i - m) % 2 != 0) continue;
        src = (i - m) / 2;
      }
      Taps& t = taps[i];
      t.src[t.n] = Reflect(src, n_in);
      t.weight[t.n] = reduce ? k[m + 2] : 2.f * k[m + 2];
      ++t.n;
    }
  }
  Image out(w, h, ch);
  if (along_x) {
    // One row: the channel count a constant where it is known (the compiler unrolls the taps).
    auto rows = [&](auto channels) {
      constexpr int kC = decltype(channels)::value;
      const int c_n = kC > 0 ? kC : ch;
      tbb::parallel_for(0, h, [&](int y) {
        const float* row = in.pixels.data() + static_cast<size_t>(y) * in.width * c_n;
        float* o = out.pixels.data() + static_cast<size_t>(y) * w * c_n;
        for (int i = 0; i < w; ++i, o += c_n) {
          const Taps& t = taps[i];
          for (int j = 0; j < t.n; ++j) {
            const float* s = row + static_cast<size_t>(t.src[j]) * c_n;
            const float wt = t.weight[j];
            for (int c = 0; c < c_n; ++c) o[c] += wt * s[c];
          }
        }
      });
    };
    if (ch == 3)
      rows(std::integral_constant<int, 3>());
    else if (ch == 1)
      rows(std::integral_constant<int, 1>());
    else
      rows(std::integral_constant<int, 0>());
  } else {
    const size_t stride = static_cast<size_t>(w) * ch;
    tbb::parallel_for(0, h, [&](int i) {
      float* o = out.pixels.data() + i * stride;
      const Taps& t = taps[i];
      for (int j = 0; j < t.n; ++j) {
        const float* s = in.pixels.data() + static_cast<size_t>(t.src[j]) * stride;
        const float wt = t.weight[j];
        for (size_t q = 0; q < stride; ++q) o[q] += wt * s[q];
      }
    });
  }
  return out;
}
}  // namespace

std::array<float, 5> PyramidKernel(double a) {
  const float b = 0.25f, c = static_cast<float>(0.25 - a / 2);
  return {c, b, static_cast<float>(a), b, c};
}

Image Reduce(const Image& image, double a) {
  const auto k = PyramidKernel(a);
  const Image h = Pass(image, true, true, (image.width + 1) / 2, k);
  return Pass(h, false, true, (image.height + 1) / 2, k);
}

Image Expand(const Image& image, int width, int height, double a) {
  const auto k = PyramidKernel(a);
  const Image h = Pass(image, true, false, width, k);
  return Pass(h, false, false, height, k);
}

std::vector<Image> GaussianPyramid(Image image, int levels, double a) {
  std::vector<Image> g;
  g.reserve(std::max(levels, 1));
  g.push_back(std::move(image));
  while (static_cast<int>(g.size()) < levels && (g.back().width > 1 || g.back().height > 1))
    g.push_back(Reduce(g.back(), a));
  return g;
}

std::vector<Image> LaplacianPyramid(Image image, int levels, double a) {
  // The Gaussian levels become the Laplacian ones in place: L_i = G_i - EXPAND(G_{i+1}), from
  // the finest up (G_{i+1} is still whole when L_i is made).
  std::vector<Image> l = GaussianPyramid(std::move(image), levels, a);
  for (size_t i = 0; i + 1 < l.size(); ++i) {
    const Image e = Expand(l[i + 1], l[i].width, l[i].height, a);
    for (size_t p = 0; p < l[i].pixels.size(); ++p) l[i].pixels[p] -= e.pixels[p];
  }
  return l;
}

Image CollapseLaplacian(const std::vector<Image>& laplacian, double a) {
  Image s = laplacian.back();
  for (int i = static_cast<int>(laplacian.size()) - 2; i >= 0; --i) {
    s = Expand(s, laplacian[i].width, laplacian[i].height, a);
    for (size_t p = 0; p < s.pixels.size(); ++p) s.pixels[p] += laplacian[i].pixels[p];
  }
  return s;
}

}  // namespace headclone
