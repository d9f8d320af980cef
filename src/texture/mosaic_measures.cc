// What the texture result reports about its mosaic: how much of it shows the photos, where the
// seams run in texels and how smooth the mosaic is across them, and the colour step on the head
// where two pieces meet.
#include <algorithm>
#include <cmath>

#include "texture/mosaic.h"
#include "texture/texel_raster.h"

namespace headclone::mosaic {
namespace {

// Coverage: texels inside skin and hair faces, and how many of them show photo pixels.
void MeasureCoverage(const TexelCover& cover, const MosaicSources& sources, PhotoTextureResult* r) {
  long sampled = 0, photo = 0;
  for (size_t i = 0; i < cover.piece.size(); ++i) {
    if (cover.piece[i] < 0) continue;
    ++sampled;
    photo += sources.valid[cover.piece[i]].on[i];
  }
  r->sampled_texels = static_cast<int>(sampled);
  r->photo_coverage = sampled > 0 ? static_cast<double>(photo) / sampled : 0;
}

// Seams in texel coordinates, and how smooth the mosaic is across them.
void MeasureSeams(const MosaicLayout& layout, PhotoTextureResult* r) {
  const int N = layout.n;
  const double s0 = layout.s0, s1 = layout.s1;
  const double top = std::min(layout.seams[0].y.front(), layout.seams[1].y.front());
  const double bottom = std::max(layout.seams[0].y.back(), layout.seams[1].y.back());
  double across = 0, beside = 0;
  int n_across = 0, n_beside = 0;
  for (int j = 0; j < N; ++j) {
    const double t = layout.TexelT(j);
    if (t > top || t < bottom) continue;
    for (int k = 0; k < 2; ++k) {
      const double s = k == 0 ? layout.line_x[0][j] : -layout.line_x[1][j];
      const double x = (s - s0) / (s1 - s0) * N;
      r->seams[k].emplace_back(x, j + 0.5);
      const int c = static_cast<int>(x);
      if (c < 10 || c + 10 >= N) continue;
      auto grad = [&](int cc) {
        return std::abs(Luma(r->image, cc + 1, j) - Luma(r->image, cc - 1, j)) / 2;
      };
      across += grad(c);
      ++n_across;
      beside += grad(c - 8) + grad(c + 8);
      n_beside += 2;
    }
  }
  r->seam_gradient_ratio =
      n_across > 0 && beside > 0 ? (across / n_across) / (beside / n_beside) : 0;
}

// The step on the head: a vertex two pieces share, its two texture coordinates compared, against
// the difference along an edge inside a piece.
void MeasureBoundaryStep(const Eigen::MatrixXi& F, const std::vector<int>& textured_faces,
                         const MosaicLayout& layout, PhotoTextureResult* r) {
  const int N = layout.n;
  const double s0 = layout.s0, s1 = layout.s1, t0 = layout.t0, t1 = layout.t1;
  const std::vector<int>& uv_of = layout.uv_of;
  const std::vector<Eigen::Vector2d>& st = layout.st;
  auto luma_at = [&](const Eigen::Vector2d& q) {
    float c[3];
    SampleRgb(r->image, (q.x() - s0) / (s1 - s0) * N, (t1 - q.y()) / (t1 - t0) * N, c);
    return 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
  };
  double step = 0, inside = 0;
  long n_step = 0, n_inside = 0;
  for (size_t v = 0; v < uv_of.size() / 3; ++v) {  // a vertex's rows, piece by piece
    int previous = -1;
    for (int k = 0; k < 3; ++k) {
      const int row = uv_of[3 * v + k];
      if (row < 0) continue;
      if (previous >= 0) {
        step += std::abs(luma_at(st[previous]) - luma_at(st[row]));
        ++n_step;
      }
      previous = row;
    }
  }
  for (size_t k = 0; k < textured_faces.size(); ++k) {
    const int f = textured_faces[k];
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector2d& a = st[uv_of[3 * F(f, j) + layout.piece[k]]];
      const Eigen::Vector2d& b = st[uv_of[3 * F(f, (j + 1) % 3) + layout.piece[k]]];
      inside += std::abs(luma_at(a) - luma_at(b));
      ++n_inside;
    }
  }
  r->boundary_vertices = static_cast<int>(n_step);
  r->boundary_step_ratio = n_step > 0 && inside > 0 ? (step / n_step) / (inside / n_inside) : 0;
}

}  // namespace

void MeasureMosaic(const Eigen::MatrixXi& F, const std::vector<int>& textured_faces,
                   const MosaicLayout& layout, const TexelCover& cover,
                   const MosaicSources& sources, PhotoTextureResult* result) {
  MeasureCoverage(cover, sources, result);
  MeasureSeams(layout, result);
  MeasureBoundaryStep(F, textured_faces, layout, result);
}

}  // namespace headclone::mosaic
