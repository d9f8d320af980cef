#include "texture/photo_texture.h"

#include <chrono>

#include "texture/mosaic.h"

namespace headclone {

const std::vector<std::string> kFeatureLinePoints = {
    "head_top",           "hair_silhouette_2_l", "hairline_corner_l", "brow_outer_l", "cheekbone_l",
    "face_mouth_level_l", "jaw_angle_l",         "neck_top_l",        "neck_bottom_l"};

Status PhotoTextureOptions::Check() const {
  if (size < 256 || size > 8192)
    return Status::InvalidArgument("texture size must be in 256..8192");
  if (!(silhouette_erosion_px >= 0 && silhouette_erosion_px <= 20))
    return Status::InvalidArgument("silhouette erosion must be in 0..20 pixels");
  if (!(min_view_cosine >= 0 && min_view_cosine < 1))
    return Status::InvalidArgument("minimum view cosine must be in 0..1");
  if (levels < 0 || levels > 14) return Status::InvalidArgument("spline levels must be in 0..14");
  if (cross_blend_rings < 0 || cross_blend_rings > 20)
    return Status::InvalidArgument("cross-blend rings must be in 0..20");
  return Status::Ok();
}

Status PhotoTexturer::Create(const GenericHead& head, const PhotoTextureOptions& options,
                             PhotoTexturer* texturer) {
  Status s = options.Check();
  if (!s.ok()) return s;
  PhotoTexturer t;
  t.head_ = &head;
  t.options_ = options;
  for (const std::string& name : kFeatureLinePoints) {
    const int i = head.FindPoint(name);
    if (i < 0) return Status::InvalidArgument("generic head lacks feature-line point " + name);
    const std::string& m = head.points[i].mirror;
    const int j = m.empty() ? i : head.FindPoint(m);
    if (j < 0) return Status::InvalidArgument("generic head lacks the mirror of " + name);
    t.line_points_[0].push_back(i);
    t.line_points_[1].push_back(j);
  }
  const int skin = head.mesh.FindPart("skin"), hair = head.mesh.FindPart("hair");
  if (skin < 0) return Status::InvalidArgument("generic head has no skin part");
  for (int f = 0; f < head.mesh.num_faces(); ++f) {
    const int p = head.mesh.face_part(f);
    if (p == skin || p == hair) t.textured_faces_.push_back(f);
  }
  *texturer = std::move(t);
  return Status::Ok();
}

Status PhotoTexturer::Apply(const NormalizedPhotos& photos, const ViewFrame& front_pixels,
                            const ViewFrame& side_pixels, const Eigen::MatrixXd& points,
                            const Mesh& mesh, const Similarity& to_generic,
                            PhotoTextureResult* result) const {
  const auto t_start = std::chrono::steady_clock::now();
  const GenericHead& head = *head_;
  if (mesh.num_vertices() != head.mesh.num_vertices() || mesh.num_faces() != head.mesh.num_faces())
    return Status::InvalidArgument("texture: the head does not have the generic head's topology");
  if (points.rows() != static_cast<int>(head.points.size()) || points.cols() != 3)
    return Status::InvalidArgument("texture: expected one 3D point per feature point");
  if (photos.front.empty()) return Status::InvalidArgument("texture: no front photo");
  PhotoTextureResult r;

  // The head in the photos' frame, and where its skin and hair go in the mosaic.
  const Eigen::MatrixXd P = to_generic.Invert(mesh.V);
  mosaic::MosaicLayout layout;
  Status s = mosaic::LayOutMosaic(P, mesh.F, textured_faces_, line_points_, points, options_.size,
                                  &layout);
  if (!s.ok()) return s;
  r.faces_per_piece = layout.faces_per_piece;
  r.s_min = layout.s0, r.s_max = layout.s1, r.t_min = layout.t0, r.t_max = layout.t1;
  const mosaic::TexelCover cover = mosaic::CoverTexels(P, mesh.F, textured_faces_, layout);

  // The three sources on the whole mosaic, filled where the photos do not show the head, the
  // side's colour matched to the front's and both photos blended across the piece boundary.
  mosaic::MosaicSources sources =
      mosaic::ResampleSources(photos, front_pixels, side_pixels, layout, cover, options_);
  mosaic::FillSources(photos.has_side, layout, &sources);
  if (photos.has_side && options_.match_side_colour) mosaic::MatchSideColours(layout, &sources);
  if (photos.has_side && options_.cross_blend_rings > 0)
    mosaic::CrossBlend(P, mesh.F, textured_faces_, layout, options_.cross_blend_rings, &sources);

  // The multiresolution spline along the feature lines, the textured mesh, the measures.
  r.image = mosaic::MergeMosaic(std::move(sources.colour), layout, options_.levels);
  r.mesh = mosaic::TexturedMesh(mesh, textured_faces_, layout, r.image);
  mosaic::MeasureMosaic(mesh.F, textured_faces_, layout, cover, sources, &r);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  *result = std::move(r);
  return Status::Ok();
}

}  // namespace headclone
