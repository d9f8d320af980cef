// Which piece covers each texel of the mosaic, and how squarely that piece's photo sees the
// surface there (the cosine between the face normal and the view direction).
#include <Eigen/Geometry>

#include <tbb/parallel_for.h>

#include "texture/mosaic.h"
#include "texture/texel_raster.h"

namespace headclone::mosaic {

TexelCover CoverTexels(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F,
                       const std::vector<int>& textured_faces, const MosaicLayout& layout) {
  const int N = layout.n;
  const double s0 = layout.s0, s1 = layout.s1, t0 = layout.t0, t1 = layout.t1;
  TexelCover cover;
  cover.piece.assign(static_cast<size_t>(N) * N, -1);
  cover.cosine.assign(static_cast<size_t>(N) * N, 1.f);
  const Eigen::Vector3d view_dir[3] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                       -Eigen::Vector3d::UnitX()};
  std::vector<std::array<Eigen::Vector2d, 3>> texel_q(textured_faces.size());
  std::vector<float> face_cos(textured_faces.size());
  tbb::parallel_for(size_t{0}, textured_faces.size(), [&](size_t k) {
    const int f = textured_faces[k];
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector2d& a = layout.st[layout.uv_of[3 * F(f, j) + layout.piece[k]]];
      texel_q[k][j] = {(a.x() - s0) / (s1 - s0) * N, (t1 - a.y()) / (t1 - t0) * N};
    }
    const Eigen::Vector3d e1 = (P.row(F(f, 1)) - P.row(F(f, 0))).transpose();
    const Eigen::Vector3d e2 = (P.row(F(f, 2)) - P.row(F(f, 0))).transpose();
    const double len = e1.cross(e2).norm();
    face_cos[k] =
        len > 0 ? static_cast<float>(e1.cross(e2).dot(view_dir[layout.piece[k]]) / len) : 0.f;
  });
  const std::vector<std::vector<int>> band_faces =
      TrianglesPerBand(texel_q.size(), N, [&](size_t k) { return texel_q[k]; });
  tbb::parallel_for(0, Bands(N), [&](int band) {
    for (const int k : band_faces[band]) {
      RasterizeTriangle(
          texel_q[k], N,
          [&](int x, int y, const Eigen::Vector3d&) {
            const size_t i = static_cast<size_t>(y) * N + x;
            cover.piece[i] = static_cast<int8_t>(layout.piece[k]);
            cover.cosine[i] = face_cos[k];
          },
          band * kBandRows, (band + 1) * kBandRows);
    }
  });
  return cover;
}

}  // namespace headclone::mosaic
