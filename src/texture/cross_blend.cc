// Across the piece boundary: near it, each piece's source shows for every surface point the
// same blend of the two photos' views of it. The side photo's weight is a property of the
// surface (per vertex: the share of side-piece faces around it, averaged over `rings` rings of
// neighbours), so a point's colour does not depend on which piece's face carries it, and the
// pieces meet without a step wherever the face boundary runs.
#include <algorithm>
#include <limits>

#include <tbb/parallel_for.h>

#include "texture/mosaic.h"
#include "texture/texel_raster.h"

namespace headclone::mosaic {
namespace {

// Per vertex (#V): the share of side-piece faces among its textured faces, averaged over `rings`
// rings of neighbours; -1 where it has no textured face.
std::vector<double> SideWeights(const Eigen::MatrixXi& F, int num_vertices,
                                const std::vector<int>& textured_faces,
                                const std::vector<int>& piece, int rings) {
  std::vector<double> w_vertex(num_vertices, -1);
  std::vector<int> faces_at(num_vertices, 0);
  std::vector<std::vector<int>> ring(num_vertices);
  for (size_t k = 0; k < textured_faces.size(); ++k) {
    for (int j = 0; j < 3; ++j) {
      const int v = F(textured_faces[k], j);
      w_vertex[v] = std::max(0.0, w_vertex[v]) + (piece[k] != kFrontPiece);
      ++faces_at[v];
      ring[v].push_back(F(textured_faces[k], (j + 1) % 3));
    }
  }
  for (int v = 0; v < num_vertices; ++v)
    if (faces_at[v] > 0) w_vertex[v] /= faces_at[v];
  for (int it = 0; it < rings; ++it) {
    std::vector<double> next = w_vertex;
    for (int v = 0; v < num_vertices; ++v) {
      if (ring[v].empty()) continue;
      double sum = w_vertex[v];
      for (int u : ring[v]) sum += w_vertex[u];
      next[v] = sum / (ring[v].size() + 1);
    }
    w_vertex = std::move(next);
  }
  return w_vertex;
}

constexpr float kNone = -std::numeric_limits<float>::infinity();

// The surface under each texel of each piece (the front-most face under a front texel,
// s = x and t = y; the outermost behind a side texel, s = PieceS and t = y): its point and
// the side weight there, by barycentric interpolation. Both are smooth: the maps are kept at
// half the texture's resolution (m texels a side). surface[k]: z (front) or |x| (sides), kNone
// where no face.
struct SurfaceMaps {
  int m = 0;
  std::array<std::vector<float>, 3> surface, weight;
};

SurfaceMaps RasterizeSurface(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F,
                             const std::vector<int>& textured_faces, const MosaicLayout& layout,
                             const std::vector<double>& w_vertex) {
  const double s0 = layout.s0, s1 = layout.s1, t0 = layout.t0, t1 = layout.t1;
  SurfaceMaps maps;
  const int M = maps.m = (layout.n + 1) / 2;
  std::array<std::vector<float>, 3>& surface = maps.surface;
  std::array<std::vector<float>, 3>& weight = maps.weight;
  struct PieceFace {
    std::array<Eigen::Vector2d, 3> q;
    Eigen::Vector3d value, w;
  };
  const size_t nf = textured_faces.size();
  std::vector<PieceFace> faces(3 * nf);  // piece k's view of face i at 3 i + k
  tbb::parallel_for(size_t{0}, nf, [&](size_t i) {
    const int f = textured_faces[i];
    for (int k = 0; k < 3; ++k) {
      PieceFace& pf = faces[3 * i + k];
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d p = P.row(F(f, j)).transpose();
        pf.q[j] = {(PieceS(k, p, layout.seams) - s0) / (s1 - s0) * M, (t1 - p.y()) / (t1 - t0) * M};
        pf.value[j] = k == kFrontPiece ? p.z() : k == kLeftPiece ? p.x() : -p.x();
        pf.w[j] = w_vertex[F(f, j)];
      }
    }
  });
  for (int k = 0; k < 3; ++k) {
    surface[k].assign(static_cast<size_t>(M) * M, kNone);
    weight[k].assign(surface[k].size(), 0.f);
  }
  std::array<std::vector<std::vector<int>>, 3> band_faces;
  for (int k = 0; k < 3; ++k)
    band_faces[k] = TrianglesPerBand(nf, M, [&](size_t i) { return faces[3 * i + k].q; });
  tbb::parallel_for(0, 3 * Bands(M), [&](int task) {
    const int k = task % 3, band = task / 3;
    std::vector<float>& d = surface[k];
    for (const int i : band_faces[k][band]) {
      const PieceFace& pf = faces[3 * i + k];
      RasterizeTriangle(
          pf.q, M,
          [&](int x, int y, const Eigen::Vector3d& b) {
            const float v = static_cast<float>(b.dot(pf.value));
            const size_t t = static_cast<size_t>(y) * M + x;
            if (v <= d[t]) return;
            d[t] = v;
            weight[k][t] = static_cast<float>(b.dot(pf.w));
          },
          band * kBandRows, (band + 1) * kBandRows);
    }
  });
  return maps;
}

}  // namespace

void CrossBlend(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F,
                const std::vector<int>& textured_faces, const MosaicLayout& layout, int rings,
                MosaicSources* sources) {
  const std::vector<double> w_vertex =
      SideWeights(F, static_cast<int>(P.rows()), textured_faces, layout.piece, rings);
  const SurfaceMaps maps = RasterizeSurface(P, F, textured_faces, layout, w_vertex);
  const int N = layout.n, M = maps.m;
  const double s0 = layout.s0, s1 = layout.s1;
  const auto& line_x = layout.line_x;
  const auto& line_z = layout.line_z;
  const std::array<Image, 3>& src = sources->colour;  // read only until the blends are written
  const std::array<Mask, 3>& valid = sources->valid;
  // The blended texels are few (near the boundary) and every blend reads the unblended
  // sources: each row's blends are listed, then written.
  struct Blend {
    int k, i;
    float rgb[3];
  };
  std::vector<std::vector<Blend>> blends(N);
  tbb::parallel_for(0, N, [&](int j) {
    const double t = layout.TexelT(j);
    // The maps' cells (2 by 2 texels) where both photos share the surface, then their texels.
    for (int m = 0; m < M; ++m) {
      const size_t idx = static_cast<size_t>(j / 2) * M + m;
      for (int k = 0; k < 3; ++k) {
        const double w_side = std::clamp(static_cast<double>(maps.weight[k][idx]), 0.0, 1.0);
        if (maps.surface[k][idx] == kNone || w_side <= 1e-3 || w_side >= 1 - 1e-3) continue;
        for (int i = 2 * m; i < std::min(N, 2 * m + 2); ++i) {
          const double s = layout.TexelS(i);
          if (!valid[k].at(i, j)) continue;
          Eigen::Vector3d p;
          if (k == kFrontPiece) {
            p = {s, t, maps.surface[k][idx]};
          } else {
            const int l = k - 1;
            const double z = k == kLeftPiece ? line_z[l][j] - (s - line_x[l][j])
                                             : line_z[l][j] + (s + line_x[l][j]);
            p = {k == kLeftPiece ? maps.surface[k][idx] : -maps.surface[k][idx], t, z};
            if ((k == kLeftPiece) != (p.x() >= 0)) continue;
          }
          // The same point in the other piece's source.
          const int other = k != kFrontPiece ? kFrontPiece : p.x() >= 0 ? kLeftPiece : kRightPiece;
          // PieceS at the row's height, where the seams are at line_x and line_z.
          const double other_s = other == kFrontPiece  ? p.x()
                                 : other == kLeftPiece ? line_x[0][j] + (line_z[0][j] - p.z())
                                                       : -line_x[1][j] - (line_z[1][j] - p.z());
          const double x = (other_s - s0) / (s1 - s0) * N;
          if (!(x >= 0 && x < N) || !valid[other].at(static_cast<int>(x), j)) continue;
          float there[3];
          SampleRgb(src[other], x, j + 0.5, there);
          const float w_here = static_cast<float>(k == kFrontPiece ? 1 - w_side : w_side);
          Blend b{k, i, {}};
          for (int c = 0; c < 3; ++c)
            b.rgb[c] = w_here * src[k].at(i, j, c) + (1 - w_here) * there[c];
          blends[j].push_back(b);
        }
      }
    }
  });
  tbb::parallel_for(0, N, [&](int j) {
    for (const Blend& b : blends[j])
      for (int c = 0; c < 3; ++c) sources->colour[b.k].at(b.i, j, c) = b.rgb[c];
  });
}

}  // namespace headclone::mosaic
