// Filling what the photos do not show (backdrop, beyond the silhouette, surface seen at a
// grazing angle) from the neighbouring head colours, before the pieces are merged.
#include <algorithm>

#include <tbb/parallel_for.h>

#include "core/pyramid.h"
#include "texture/mosaic.h"
#include "texture/texel_raster.h"

namespace headclone::mosaic {

namespace {

// The pixels of `image` not `known`, bilinearly from C, the filled colours at 1/f of the
// resolution (Image::Sample's arithmetic at ((x + 0.5) / f, (y + 0.5) / f)). The taps depend on
// the column and on the row alone, so every row of C is interpolated along x once (H), and each
// pixel then between two rows of H.
void WriteUnknown(const Image& C, int f, const Mask& known, Image* image) {
  const int ch = image->channels;
  const int w_out = image->width;
  std::vector<SampleTap> rows(image->height);
  for (int y = 0; y < image->height; ++y) rows[y] = SampleAxis((y + 0.5) / f, C.height);
  std::vector<SampleTap> cols(w_out);
  for (int x = 0; x < w_out; ++x) cols[x] = SampleAxis((x + 0.5) / f, C.width);
  Image H(w_out, C.height, ch);
  tbb::parallel_for(0, C.height, [&](int y) {
    const float* c = &C.pixels[static_cast<size_t>(y) * C.width * ch];
    float* h = &H.pixels[static_cast<size_t>(y) * w_out * ch];
    for (int x = 0; x < w_out; ++x) {
      const SampleTap& t = cols[x];
      const float* a = c + static_cast<size_t>(t.i0) * ch;
      const float* b = c + static_cast<size_t>(t.i1) * ch;
      for (int k = 0; k < ch; ++k)
        h[static_cast<size_t>(x) * ch + k] = a[k] * (1 - t.a) + b[k] * t.a;
    }
  });
  tbb::parallel_for(0, image->height, [&](int y) {
    const SampleTap& r = rows[y];
    const float* top = &H.pixels[static_cast<size_t>(r.i0) * w_out * ch];
    const float* bot = &H.pixels[static_cast<size_t>(r.i1) * w_out * ch];
    const uint8_t* k = &known.on[static_cast<size_t>(y) * w_out];
    float* o = &image->pixels[static_cast<size_t>(y) * w_out * ch];
    for (int x = 0; x < w_out; ++x) {
      if (k[x]) continue;
      for (size_t q = static_cast<size_t>(x) * ch; q < static_cast<size_t>(x + 1) * ch; ++q)
        o[q] = top[q] * (1 - r.a) + bot[q] * r.a;
    }
  });
}

}  // namespace

// Pull-push: pixels not known get the colour of their neighbourhood from a masked Gaussian
// pyramid (normalized convolution), finer levels winning where they have data. The filled
// colours are smooth, so the pyramid starts at a quarter of the resolution (4x4 box averages)
// and only the unknown full-resolution pixels are written, bilinearly from it.
void FillFromNeighbours(Image* image, const Mask& known) {
  const int ch = image->channels, f = 4;
  const int lw = (image->width + f - 1) / f, lh = (image->height + f - 1) / f;
  Image P0(lw, lh, ch, 0.f), W0(lw, lh, 1, 0.f);
  tbb::parallel_for(0, lh, [&](int by) {  // one row of blocks; each known pixel weighs 1
    float* w0 = &W0.pixels[static_cast<size_t>(by) * lw];
    float* p0 = &P0.pixels[static_cast<size_t>(by) * lw * ch];
    for (int y = by * f; y < std::min(image->height, (by + 1) * f); ++y) {
      const uint8_t* k = &known.on[static_cast<size_t>(y) * image->width];
      const float* v = &image->pixels[static_cast<size_t>(y) * image->width * ch];
      for (int x = 0; x < image->width; ++x) {
        if (!k[x]) continue;
        w0[x / f] += 1.f;
        for (int c = 0; c < ch; ++c) p0[(x / f) * ch + c] += v[static_cast<size_t>(x) * ch + c];
      }
    }
  });
  for (float& v : W0.pixels) v /= f * f;
  for (float& v : P0.pixels) v /= f * f;
  std::vector<Image> P, W;
  P.push_back(std::move(P0));
  W.push_back(std::move(W0));
  while (W.back().width > 1 || W.back().height > 1) {
    P.push_back(Reduce(P.back()));
    W.push_back(Reduce(W.back()));
  }
  // Coarsest level: the mean colour where nothing is known.
  double mean[4] = {0.5, 0.5, 0.5, 0.5};
  {
    double sw = 0, sc[4] = {0, 0, 0, 0};
    for (size_t i = 0; i < W[0].pixels.size(); ++i) {
      sw += W[0].pixels[i];
      for (int c = 0; c < ch; ++c) sc[c] += P[0].pixels[i * ch + c];
    }
    if (sw > 0)
      for (int c = 0; c < ch; ++c) mean[c] = sc[c] / sw;
  }
  Image C = P.back();
  for (size_t i = 0; i < W.back().pixels.size(); ++i) {
    const float w = W.back().pixels[i];
    for (int c = 0; c < ch; ++c)
      C.pixels[i * ch + c] =
          w > 1e-6f ? P.back().pixels[i * ch + c] / w : static_cast<float>(mean[c]);
  }
  for (int l = static_cast<int>(P.size()) - 2; l >= 0; --l) {
    Image up = Expand(C, P[l].width, P[l].height);
    for (size_t i = 0; i < W[l].pixels.size(); ++i) {
      const float w = W[l].pixels[i];
      const float a = std::clamp(2.f * w, 0.f, 1.f);  // confident where half the footprint is known
      if (a <= 0) continue;
      for (int c = 0; c < ch; ++c) {
        const float known = P[l].pixels[i * ch + c] / std::max(w, 1e-6f);
        up.pixels[i * ch + c] = a * known + (1 - a) * up.pixels[i * ch + c];
      }
    }
    C = std::move(up);
  }
  WriteUnknown(C, f, known, image);
}

void FillSources(bool has_side, const MosaicLayout& layout, MosaicSources* sources) {
  const int N = layout.n;
  std::array<Image, 3>& src = sources->colour;
  const std::array<Mask, 3>& valid = sources->valid;
  if (!has_side) {
    // Front photo only: the sides show what the front photo knows between the seams, carried
    // outward by the fill (the front photo's own view of the sides would land on the wrong
    // surface points there).
    Image inside = src[kFrontPiece];
    Mask inside_valid = valid[kFrontPiece];
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i) {
        const double s = layout.TexelS(i);
        if (s > layout.line_x[0][j] || s < -layout.line_x[1][j]) inside_valid.at(i, j) = 0;
      }
    FillFromNeighbours(&inside, inside_valid);
    src[kLeftPiece] = src[kRightPiece] = inside;
  }
  tbb::parallel_for(0, 3, [&](int k) {
    if (k != kFrontPiece && !has_side) return;
    FillFromNeighbours(&src[k], valid[k]);
  });
}

}  // namespace headclone::mosaic
