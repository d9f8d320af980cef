#pragma once
// The texture of a photo clone (paper 2.4): one image made from the front photo and the side
// photo, and texture coordinates of the deformed head into it.
//
// The mosaic lives in a plane (s, t) in millimetres of the photos' frames (t = y). Two feature
// lines run down each side of the head (from the top of the head past the temple, the cheek and
// the jaw angle to the neck; see kFeatureLinePoints). Between them the front photo is kept as it
// is (s = x). Beyond the line on the subject's left (+x) the side photo is warped row by row so
// that its feature line lands on the front one: s = x_line(t) + (z_line(t) - z); on the right
// the same side photo is laid out mirrored, s = -x_line(t) - (z_line(t) - z). The back of the
// head is where the two side pieces end (the mosaic's left and right edges), a texture seam
// only. The three images are merged with the Burt-Adelson multiresolution spline (core/pyramid.h,
// a = 0.4) along the feature lines; pixels the photos do not show (backdrop, beyond the
// silhouette) are filled from the neighbouring head colours by a masked pyramid (pull-push)
// before merging. Every skin and hair face takes its coordinates from one piece (front, left or
// right, chosen by the feature lines); texture coordinates are split where pieces meet. Eyes and
// teeth keep the generic head's own textures. The steps, one file each, are listed in
// texture/mosaic.h.

#include <array>
#include <string>
#include <vector>

#include "core/generic_head.h"
#include "normalize/photo_normalize.h"
#include "points/feature_points_3d.h"

namespace headclone {

/// Feature points of the subject's left feature line, top to bottom (the right line uses their
/// mirror partners; midline points are shared).
extern const std::vector<std::string> kFeatureLinePoints;

struct PhotoTextureOptions {
  int size = 2048;  ///< texture width and height in pixels (256..8192)
  /// Photo pixels dropped along the silhouette edge (anti-aliased backdrop colour).
  double silhouette_erosion_px = 2.0;
  /// Surface a photo sees more obliquely than this (cosine between the surface normal and the
  /// view direction) is filled from its neighbours instead of stretched from the photo.
  double min_view_cosine = 0.3;
  /// Match the side photo's colour to the front photo's along the seams, row by row (the two
  /// photos are rarely lit alike).
  bool match_side_colour = true;
  /// Levels of the multiresolution spline; 0 picks the number that reaches about 16 pixels.
  int levels = 0;
  /// Near the boundary between the pieces both pieces' sources show the same blend of the two
  /// photos' views of each surface point, weighted by the share of side-piece faces around it
  /// averaged over this many rings of neighbouring vertices: a point gets the same colour from
  /// a face of either piece, so the pieces meet without a step. 0: no blend.
  int cross_blend_rings = 3;
  Status Check() const;
};

struct PhotoTextureResult {
  Mesh mesh;  ///< the input head with skin and hair textured by `image` ("skin" material)
  Image image;
  /// The two feature lines in texture pixels (x right, y down), top to bottom: [0] subject's
  /// left, [1] right. The mosaic is merged along them.
  std::array<std::vector<Eigen::Vector2d>, 2> seams;
  /// Mosaic rectangle in the photos' frame (mm): s to the right, t up.
  double s_min = 0, s_max = 0, t_min = 0, t_max = 0;
  /// Share of the texels that skin and hair faces sample which show photo pixels (the rest are
  /// filled from neighbouring colours); every sampled texel is written either way.
  double photo_coverage = 0;
  int sampled_texels = 0;
  /// Faces per piece (front, left, right).
  std::array<int, 3> faces_per_piece{0, 0, 0};
  /// Mean horizontal gradient across the feature lines divided by the mean 8 texels to either
  /// side of them (1 = the seam is as smooth as its surroundings).
  double seam_gradient_ratio = 0;
  /// On the head: where a face of one piece meets a face of another, the shared vertices have
  /// two texture coordinates. The mean luminance difference of the texture between them (the
  /// colour step a viewer sees across the seam) divided by the mean difference between the two
  /// ends of an edge inside a piece (the texture's own variation over a face): 0 is no step.
  double boundary_step_ratio = 0;
  int boundary_vertices = 0;
  double seconds = 0;
};

/// Precomputes what depends on the generic head only (which faces are skin and hair, the
/// feature-line point indices); Apply runs once per photo pair.
class PhotoTexturer {
 public:
  static Status Create(const GenericHead& head, const PhotoTextureOptions& options,
                       PhotoTexturer* texturer);
  /// `points`: the 3D feature points in the photos' frame (#points by 3); `mesh`: the deformed
  /// head in the generic head's space, with to_generic taking the photo frame there;
  /// `front_pixels`, `side_pixels`: the frames through which the photos' pixels are read (the
  /// photos' frames as their pixels see the head, pipeline/pixel_frame.h; photos.front_frame and
  /// side_frame themselves when they need no correction).
  Status Apply(const NormalizedPhotos& photos, const ViewFrame& front_pixels,
               const ViewFrame& side_pixels, const Eigen::MatrixXd& points, const Mesh& mesh,
               const Similarity& to_generic, PhotoTextureResult* result) const;
  const PhotoTextureOptions& options() const { return options_; }

 private:
  const GenericHead* head_ = nullptr;
  PhotoTextureOptions options_;
  std::array<std::vector<int>, 2> line_points_;  // left, right (indices into head.points)
  std::vector<int> textured_faces_;              // skin and hair faces
};

}  // namespace headclone
