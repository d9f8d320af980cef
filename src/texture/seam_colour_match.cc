// The side photo's colour matched to the front photo's along the seams, row by row: the two
// photos are rarely lit alike.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "texture/mosaic.h"

namespace headclone::mosaic {
namespace {

// How far from the seam the side photo's colour correction reaches (Gaussian fall-off, mm):
// near the seam the side matches the front photo, far behind it keeps its own colour.
constexpr double kGainFalloffMm = 30.0;

// The two photos are lit differently. Scale each row of a side source so that its mean colour in
// a band of +-15 mm around the seam matches the front source's there (where both show the photo),
// the gains smoothed over +-15 mm of height, clamped to 0.5..2 and fading with the distance from
// the seam (falloff_mm). The spline then only has to
// hide what is left, and the pieces meet at one brightness on the head.
void MatchColourAtSeam(const Mask& front_valid, const Image& front, const Mask& side_valid,
                       const std::vector<double>& seam_s, double s0, double s1, double t_extent,
                       double falloff_mm, Image* side) {
  const int N = side->width;
  const double texel_s = (s1 - s0) / N, band = 15.0;
  std::vector<Eigen::Vector3d> gain(N, Eigen::Vector3d::Constant(-1));
  for (int j = 0; j < N; ++j) {
    const int c = static_cast<int>((seam_s[j] - s0) / texel_s);
    const int w = static_cast<int>(band / texel_s);
    Eigen::Vector3d sf = Eigen::Vector3d::Zero(), ss = Eigen::Vector3d::Zero();
    int n = 0;
    for (int i = std::max(0, c - w); i <= std::min(N - 1, c + w); ++i) {
      if (!front_valid.at(i, j) || !side_valid.at(i, j)) continue;
      for (int ch = 0; ch < 3; ++ch) sf[ch] += front.at(i, j, ch), ss[ch] += side->at(i, j, ch);
      ++n;
    }
    if (n >= 4 && ss.minCoeff() > 1e-3) gain[j] = sf.cwiseQuotient(ss).cwiseMax(0.5).cwiseMin(2.0);
  }
  const int r = std::max(1, static_cast<int>(band / (t_extent / N)));
  std::vector<Eigen::Vector3d> smooth(N, Eigen::Vector3d::Ones());
  int known = 0;
  for (int j = 0; j < N; ++j) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (int q = std::max(0, j - r); q <= std::min(N - 1, j + r); ++q)
      if (gain[q].x() >= 0) sum += gain[q], ++n;
    if (n > 0) smooth[j] = sum / n, ++known;
  }
  if (known == 0) return;
  // Rows without a measurement take the nearest measured row's gain.
  for (int j = 0, last = -1; j < N; ++j) {
    bool has = false;
    for (int q = std::max(0, j - r); q <= std::min(N - 1, j + r) && !has; ++q)
      has = gain[q].x() >= 0;
    if (has)
      last = j;
    else if (last >= 0)
      smooth[j] = smooth[last];
  }
  for (int j = N - 1, last = -1; j >= 0; --j) {
    bool has = false;
    for (int q = std::max(0, j - r); q <= std::min(N - 1, j + r) && !has; ++q)
      has = gain[q].x() >= 0;
    if (has)
      last = j;
    else if (last >= 0 && smooth[j] == Eigen::Vector3d::Ones())
      smooth[j] = smooth[last];
  }
  tbb::parallel_for(0, N, [&](int j) {
    for (int i = 0; i < N; ++i) {
      const double d = (s0 + (i + 0.5) * texel_s - seam_s[j]) / falloff_mm;
      // Beyond d^2 = 18.1 the fall-off is below 1.4e-8 and, |smooth - 1| being at most 1, the
      // gain rounds to 1.f exactly: the exponential is not needed there.
      const double f = d * d > 18.1 ? 0.0 : std::exp(-d * d);
      for (int ch = 0; ch < 3; ++ch) {
        const double g = 1 + f * (smooth[j][ch] - 1);
        side->at(i, j, ch) = std::min(1.f, side->at(i, j, ch) * static_cast<float>(g));
      }
    }
  });
}

}  // namespace

void MatchSideColours(const MosaicLayout& layout, MosaicSources* sources) {
  const int N = layout.n;
  std::array<Image, 3>& src = sources->colour;
  const std::array<Mask, 3>& valid = sources->valid;
  for (int k : {kLeftPiece, kRightPiece}) {
    const int l = k - 1;
    std::vector<double> seam_s(N);
    for (int j = 0; j < N; ++j)
      seam_s[j] = k == kLeftPiece ? layout.line_x[l][j] : -layout.line_x[l][j];
    MatchColourAtSeam(valid[kFrontPiece], src[kFrontPiece], valid[k], seam_s, layout.s0, layout.s1,
                      layout.t1 - layout.t0, kGainFalloffMm, &src[k]);
  }
}

}  // namespace headclone::mosaic
