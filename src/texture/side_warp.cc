// The three pieces' sources resampled onto the whole mosaic (paper 2.4): the front photo as it
// is (s = x), the side photo warped row by row so that its feature line lands on the front one
// (left: s = x_line(t) + (z_line(t) - z); right, mirrored: s = -x_line(t) - (z_line(t) - z)).
// Surface the photo sees at a grazing angle counts as not shown (filled instead of stretched).
#include <tbb/parallel_for.h>

#include "texture/mosaic.h"
#include "texture/texel_raster.h"

namespace headclone::mosaic {

MosaicSources ResampleSources(const NormalizedPhotos& photos, const MosaicLayout& layout,
                              const TexelCover& cover, const PhotoTextureOptions& options) {
  const int N = layout.n;
  const double erosion = options.silhouette_erosion_px;
  const Image front_mask =
      SilhouetteMask(photos.front, photos.front_m.left_edge, photos.front_m.right_edge,
                     photos.front_coverage, erosion);
  Image side_mask;
  if (photos.has_side) {
    side_mask = SilhouetteMask(photos.side, photos.side_m.front_edge, photos.side_m.back_edge,
                               photos.side_coverage, erosion);
  }
  MosaicSources sources;
  std::array<Image, 3>& src = sources.colour;
  std::array<Image, 3>& valid = sources.valid;
  for (int k = 0; k < 3; ++k) {
    src[k] = Image(N, N, 3, 0.f);
    valid[k] = Image(N, N, 1, 0.f);
  }
  const auto& line_x = layout.line_x;
  const auto& line_z = layout.line_z;
  tbb::parallel_for(0, N, [&](int j) {
    const double t = layout.TexelT(j);
    for (int i = 0; i < N; ++i) {
      const double s = layout.TexelS(i);
      if (cover.cosine[static_cast<size_t>(j) * N + i] < options.min_view_cosine) continue;
      for (int k = 0; k < 3; ++k) {
        const Image* photo;
        const Image* mask;
        Eigen::Vector2d px;
        if (k == kFrontPiece) {
          photo = &photos.front, mask = &front_mask;
          px = photos.front_frame.ToPixel({s, t});
        } else {
          if (!photos.has_side) continue;
          photo = &photos.side, mask = &side_mask;
          const int l = k - 1;
          const double z = k == kLeftPiece ? line_z[l][j] - (s - line_x[l][j])
                                           : line_z[l][j] + (s + line_x[l][j]);
          px = photos.side_frame.ToPixel({z, t});
        }
        if (!(px.x() >= 0 && px.y() >= 0 && px.x() < photo->width && px.y() < photo->height))
          continue;
        if (mask->at(static_cast<int>(px.x()), static_cast<int>(px.y()), 0) < 0.5f) continue;
        valid[k].at(i, j, 0) = 1.f;
        SampleRgb(*photo, px.x(), px.y(), &src[k].at(i, j, 0));
      }
    }
  });
  return sources;
}

}  // namespace headclone::mosaic
