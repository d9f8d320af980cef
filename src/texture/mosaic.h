#pragma once
// The steps of PhotoTexturer::Apply (photo_texture.h), in the order it runs them, and the data
// they hand on. Internal to the texture module: only its .cc files include this header.
//
//   LayOutMosaic       mosaic_layout.cc        pieces, seams, (s, t) coordinates, the rectangle
//   CoverTexels        texel_cover.cc          which piece covers each texel, at what view angle
//   SilhouetteMask     silhouette_mask.cc      where each photo shows the subject
//   ResampleSources    side_warp.cc            the front photo as is, the side photo warped
//   FillSources        pull_push_fill.cc       what the photos do not show, from its neighbours
//   MatchSideColours   seam_colour_match.cc    the side photo's colour matched at the seams
//   CrossBlend         cross_blend.cc          both photos blended across the piece boundary
//   MergeMosaic        multiresolution_mosaic.cc  the Burt-Adelson spline along the seams
//   TexturedMesh       textured_mesh.cc        the head with its new texture coordinates
//   MeasureMosaic      mosaic_measures.cc      coverage and the seams' smoothness

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "core/image.h"
#include "core/mesh.h"
#include "core/status.h"
#include "normalize/photo_normalize.h"
#include "texture/photo_texture.h"

namespace headclone::mosaic {

enum Piece { kFrontPiece = 0, kLeftPiece = 1, kRightPiece = 2 };

/// A feature line as functions of height: x(y) and z(y), piecewise linear between its points
/// (sorted by height), constant beyond its ends.
struct FeatureLine {
  std::vector<double> y, x, z;  // y decreasing
  /// Keeps heights strictly decreasing (points within 1e-6 of the previous height are dropped);
  /// x is taken as |x|.
  void Build(const std::vector<Eigen::Vector3d>& pts);
  void At(double t, double* xo, double* zo) const;
};

/// s of a photo-frame point in a piece (the mosaic's horizontal coordinate, mm).
double PieceS(int piece, const Eigen::Vector3d& p, const std::array<FeatureLine, 2>& lines);

/// Where the textured faces go in the mosaic. Units: mm of the photos' frame (s right, t up).
struct MosaicLayout {
  int n = 0;  ///< texels a side
  /// Per textured face (PhotoTexturer's order): its piece.
  std::vector<int> piece;
  std::array<int, 3> faces_per_piece{0, 0, 0};
  /// The seams the mosaic is cut along (subject's left, right), from the pieces' vertices.
  std::array<FeatureLine, 2> seams;
  /// (s, t) of a vertex in a piece: st[uv_of[3 v + piece]] (-1: the vertex is in no face of
  /// that piece).
  std::vector<int> uv_of;
  std::vector<Eigen::Vector2d> st;
  /// The mosaic rectangle (all coordinates and a 2 % margin).
  double s0 = 0, s1 = 0, t0 = 0, t1 = 0;
  /// The seams at each texel row's height: |x| and z (index: texel row).
  std::array<std::vector<double>, 2> line_x, line_z;
  double TexelS(int i) const { return s0 + (i + 0.5) / n * (s1 - s0); }
  double TexelT(int j) const { return t1 - (j + 0.5) / n * (t1 - t0); }
};

/// The feature lines through `points` (#points by 3, photo frame) at `line_points` (left, right),
/// each textured face's piece, the seams, the coordinates and the rectangle. `P`: the head's
/// vertices in the photos' frame (#V by 3); `F` its faces. Errors: a feature line with fewer
/// than 3 distinct heights.
Status LayOutMosaic(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F,
                    const std::vector<int>& textured_faces,
                    const std::array<std::vector<int>, 2>& line_points,
                    const Eigen::MatrixXd& points, int n, MosaicLayout* layout);

/// Per texel (row-major, n by n): the piece whose face covers it (-1: none) and the cosine
/// between that face's normal and its photo's view direction (1 where no face).
struct TexelCover {
  std::vector<int8_t> piece;
  std::vector<float> cosine;
};
TexelCover CoverTexels(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F,
                       const std::vector<int>& textured_faces, const MosaicLayout& layout);

/// One byte a pixel, row-major: 1 where something holds, else 0.
struct Mask {
  int width = 0, height = 0;
  std::vector<uint8_t> on;
  Mask() = default;
  Mask(int w, int h) : width(w), height(h), on(static_cast<size_t>(w) * h, 0) {}
  bool at(int x, int y) const { return on[static_cast<size_t>(y) * width + x] != 0; }
  uint8_t& at(int x, int y) { return on[static_cast<size_t>(y) * width + x]; }
};

/// The three pieces' sources on the whole mosaic (RGB, n by n) and where each shows photo
/// pixels.
struct MosaicSources {
  std::array<Image, 3> colour;
  std::array<Mask, 3> valid;
};

/// Where `photo` shows the subject: inside its silhouette's per-row
/// extents [lo, hi] and, when `coverage` is given (photo-sized, one channel), where it shows the
/// subject, both eroded by `erosion` pixels.
Mask SilhouetteMask(const Image& photo, const std::vector<int>& lo, const std::vector<int>& hi,
                    const Image& coverage, double erosion);

/// Every texel sampled from the photo its piece uses: front s = x, side warped row by row along
/// the seams (z = z_seam - (s - x_seam) on the left, mirrored on the right), where the photo's
/// eroded silhouette shows the subject and the surface faces the camera (min_view_cosine). The
/// photos' pixels are read through `front_pixels` and `side_pixels` (PhotoTexturer::Apply).
MosaicSources ResampleSources(const NormalizedPhotos& photos, const ViewFrame& front_pixels,
                              const ViewFrame& side_pixels, const MosaicLayout& layout,
                              const TexelCover& cover, const PhotoTextureOptions& options);

/// Pull-push: pixels not `known` get the colour of their neighbourhood from a masked Gaussian
/// pyramid (normalized convolution).
void FillFromNeighbours(Image* image, const Mask& known);
/// Fills what each source does not show. Without a side photo the side pieces show what the
/// front photo knows between the seams, carried outward by the fill.
void FillSources(bool has_side, const MosaicLayout& layout, MosaicSources* sources);

/// Scales each row of the side pieces' sources so that their colour matches the front source's
/// along the seams (MatchColourAtSeam).
void MatchSideColours(const MosaicLayout& layout, MosaicSources* sources);

/// Near the piece boundary each piece's source shows, for every surface point, the same blend
/// of the two photos' views of it, weighted by the share of side-piece faces around the point
/// averaged over `rings` rings of neighbouring vertices. `P`, `F`: the head in the photos' frame.
void CrossBlend(const Eigen::MatrixXd& P, const Eigen::MatrixXi& F,
                const std::vector<int>& textured_faces, const MosaicLayout& layout, int rings,
                MosaicSources* sources);

/// The sources merged along the seams by the multiresolution spline (`levels`; 0: the number
/// that reaches about 16 texels), clamped to [0, 1]. The sources are consumed.
Image MergeMosaic(std::array<Image, 3> colour, const MosaicLayout& layout, int levels);

/// `mesh` with skin and hair (`textured_faces`) taking their coordinates from the layout and
/// the "skin" material with `image`; eyes and teeth keep the generic coordinates and materials.
Mesh TexturedMesh(const Mesh& mesh, const std::vector<int>& textured_faces,
                  const MosaicLayout& layout, const Image& image);

/// Photo coverage, the seams in texel coordinates and their gradient ratio, and the boundary
/// step ratio (PhotoTextureResult's fields), of the merged `result->image`.
void MeasureMosaic(const Eigen::MatrixXi& F, const std::vector<int>& textured_faces,
                   const MosaicLayout& layout, const TexelCover& cover,
                   const MosaicSources& sources, PhotoTextureResult* result);

}  // namespace headclone::mosaic
