// The three pieces' sources resampled onto the whole mosaic (paper 2.4): the front photo as it
// is (s = x), the side photo warped row by row so that its feature line lands on the front one
// (left: s = x_line(t) + (z_line(t) - z); right, mirrored: s = -x_line(t) - (z_line(t) - z)).
// Surface the photo sees at a grazing angle counts as not shown (filled instead of stretched).
#include <tbb/parallel_for.h>

#include "texture/mosaic.h"
#include "texture/texel_raster.h"

namespace headclone::mosaic {

MosaicSources ResampleSources(const NormalizedPhotos& photos, const ViewFrame& front_pixels,
                              const ViewFrame& side_pixels, const MosaicLayout& layout,
                              const TexelCover& cover, const PhotoTextureOptions& options) {
  const int N = layout.n;
  const double erosion = options.silhouette_erosion_px;
  const Mask front_mask = SilhouetteMask(photos.front, photos.front_m.left_edge,
                                         photos.front_m.right_edge, photos.front_coverage, erosion);
  Mask side_mask;
  if (photos.has_side) {
    side_mask = SilhouetteMask(photos.side, photos.side_m.front_edge, photos.side_m.back_edge,
                               photos.side_coverage, erosion);
  }
  MosaicSources sources;
  std::array<Image, 3>& src = sources.colour;
  std::array<Mask, 3>& valid = sources.valid;
  for (int k = 0; k < 3; ++k) {
    src[k] = Image(N, N, 3, 0.f);
    valid[k] = Mask(N, N);
  }
  const auto& line_x = layout.line_x;
  const auto& line_z = layout.line_z;
  // ViewFrame::ToPixel, one axis at a time: the front photo's column depends on the texel's
  // column alone, both photos' rows on the texel's row alone.
  const ViewFrame& ff = front_pixels;
  const ViewFrame& sf = side_pixels;
  auto pixel_x = [](const ViewFrame& v, double h) {
    return v.origin.x() + v.h_sign * h / v.mm_per_pixel;
  };
  auto pixel_y = [](const ViewFrame& v, double t) {
    return v.origin.y() + (v.y0 - t) / v.mm_per_pixel;
  };
  std::vector<double> front_x(N);
  std::vector<SampleTap> front_tap(N);
  for (int i = 0; i < N; ++i) {
    front_x[i] = pixel_x(ff, layout.TexelS(i));
    front_tap[i] = SampleAxis(front_x[i], photos.front.width);
  }
  // One photo's sample at (x, y) (y: the texel row's), where its mask shows the subject.
  auto sample = [&](const Image& photo, const Mask& mask, double x, double y, const SampleTap* tx,
                    const SampleTap& ty, int k, size_t texel) {
    if (!(x >= 0 && y >= 0 && x < photo.width && y < photo.height)) return;
    if (!mask.at(static_cast<int>(x), static_cast<int>(y))) return;
    valid[k].on[texel] = 1;
    SampleRgb(photo, tx ? *tx : SampleAxis(x, photo.width), ty, &src[k].pixels[3 * texel]);
  };
  tbb::parallel_for(0, N, [&](int j) {
    const double t = layout.TexelT(j);
    const double front_y = pixel_y(ff, t);
    const SampleTap front_ty = SampleAxis(front_y, photos.front.height);
    const double side_y = photos.has_side ? pixel_y(sf, t) : 0;
    const SampleTap side_ty =
        photos.has_side ? SampleAxis(side_y, photos.side.height) : SampleTap{};
    for (int i = 0; i < N; ++i) {
      const size_t texel = static_cast<size_t>(j) * N + i;
      if (cover.cosine[texel] < options.min_view_cosine) continue;
      sample(photos.front, front_mask, front_x[i], front_y, &front_tap[i], front_ty, kFrontPiece,
             texel);
      if (!photos.has_side) continue;
      const double s = layout.TexelS(i);
      for (int k : {kLeftPiece, kRightPiece}) {
        const int l = k - 1;
        const double z =
            k == kLeftPiece ? line_z[l][j] - (s - line_x[l][j]) : line_z[l][j] + (s + line_x[l][j]);
        sample(photos.side, side_mask, pixel_x(sf, z), side_y, nullptr, side_ty, k, texel);
      }
    }
  });
  return sources;
}

}  // namespace headclone::mosaic
