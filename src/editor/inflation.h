#pragma once
// Inflation of a surface to a drawn silhouette (FaceSketch, seed 000 section 4.4, the hair; the
// cross-section by a profile curve, Levet, Granier, Schlick, seed 003). A closed silhouette drawn
// in a view's image plane is inflated into a solid: along each vertical chord of the silhouette
// (the seed's upward and downward rays from a point to the border) the solid reaches, in front of
// and behind the silhouette plane, the larger of the seed's two heights: half the chord times the
// profile about the chord's middle (both ends off the surface: a round cross-section, the
// semicircle), and, from an end that lies over the surface, the surface's own depth there times
// the profile from that end (the hair's border on the head: a quarter ellipse). The profile is the
// round one, sqrt(1 - s^2), unless a drawn profile curve replaces it, over the whole silhouette
// (the paper's global edit) or inside a region of it (its local edit). The surface is then moved
// onto the solid's boundary along its normals: a vertex inside the solid is pushed out to it
// (inflated), a vertex outside it pulled in (deflated) in proportion to how much its normal lies
// in the image plane, so that the surface's outline in that view follows the silhouette while the
// parts that face the view keep their shape; a smooth union over a blend band makes the border
// seamless, and the move fades near held vertices (the operator's pins).
//
// Plain inputs, for the editor (editor/surface_edits.h) and for any caller with a silhouette in a
// view (an automatic hair volume from the photo silhouettes): a closed polygon in the pixels of a
// camera, the camera, the profiles, the mesh in millimetres and a vertex mask. Precompute
// (InflationField::Create), then apply (ComputeInflation: vertex displacements).

#include <vector>

#include "core/mesh.h"
#include "core/status.h"
#include "render/camera.h"

namespace headclone {

/// A profile curve: the cross-section's height (relative: 1 is the round profile's top) against
/// s, the place along a chord from its middle (0) to its end (1). Empty: the round profile
/// sqrt(1 - s^2). Otherwise samples (s, height), s increasing in [0, 1], heights not negative,
/// the last at (1, 0) (the silhouette's border); linear between samples.
struct InflationProfile {
  std::vector<Eigen::Vector2d> points;
  /// The height at s (clamped to [0, 1]).
  double At(double s) const;
  bool operator==(const InflationProfile& o) const { return points == o.points; }
};

/// A profile curve applied inside a region of the silhouette only (seed 003's local edit).
struct LocalProfile {
  std::vector<Eigen::Vector2d> region;  ///< closed outline, the view's pixels
  InflationProfile profile;
  bool operator==(const LocalProfile& o) const {
    return region == o.region && profile == o.profile;
  }
};

/// What is inflated: the silhouette and its cross-section.
struct InflationShape {
  std::vector<Eigen::Vector2d> silhouette;  ///< closed outline, the view's pixels
  InflationProfile profile;                 ///< the global profile (empty: round)
  std::vector<LocalProfile> local;          ///< later ones win where they overlap
  bool operator==(const InflationShape& o) const {
    return silhouette == o.silhouette && profile == o.profile && local == o.local;
  }
};

struct InflationOptions {
  /// The solid's heights are tabulated on a grid over the silhouette's bounding box of at most
  /// this many cells along its longer side (cells at least a quarter of a pixel).
  int max_grid_cells = 256;
  /// Width (mm) of the smooth union of the surface and the solid (the blend at the border).
  double blend_mm = 3;
  /// A vertex moves by at most this much (mm); deflation fades out toward it.
  double reach_mm = 60;
  double step_mm = 0.5;  ///< the march along a vertex's normal to the solid's boundary
  /// A vertex deflates fully when its normal's part in the image plane is 1, not at all below
  /// this part (a smooth step between).
  double grazing_from = 0.5;
  /// ... and only near the middle surface, where the view's outline is: fully on it, not at all
  /// this far (mm) in front of or behind it (a brow under a silhouette's border is left).
  double rim_mm = 20;
  /// The move fades to 0 over this distance (mm, along the chord) toward a stretch of the
  /// silhouette that lies over the surface (the hair's border on the head: no crease there).
  double seam_mm = 12;
  /// The move fades to 0 over this distance (mm) from a held vertex.
  double pin_blend_mm = 10;
  /// A chord's end counts as over the surface when the surface there lies this far (mm) or more
  /// from the silhouette plane.
  double surface_mm = 1;
  double max_profile_height = 3;  ///< profile heights are refused beyond this
  Status Check() const;
};

/// A profile's samples checked (see InflationProfile); empty passes.
Status CheckProfile(const InflationProfile& profile, const InflationOptions& options);

/// A profile curve from a sketch of its quarter (seed 003: the rest by symmetry, closed on the
/// sketching zone's axes): the stroke (pixels) starts at the silhouette's border (s = 1, height
/// 0) and runs sideways to the middle (s = 0); its width is the unit of height, measured upward
/// from its start (a quarter circle is the round profile). Sampled at 33 evenly spaced s (the
/// highest of the stroke's crossings at each, 1/1000 kept), the last at (1, 0); heights clamped
/// to [0, max_profile_height]. Refused when the stroke is less than 5 pixels wide.
Status ProfileFromSketch(const std::vector<Eigen::Vector2d>& stroke,
                         const InflationOptions& options, InflationProfile* profile);

/// The inflated solid of a silhouette in a camera's view: heights in front of and behind the
/// middle surface on a grid of the image plane. The middle surface (the seed's silhouette plane,
/// z = 0, made to pass through the surface's own outline) lies halfway between the nearest and
/// the farthest surface where there is one, and carries that depth on beyond the surface's
/// outline (along the view's columns, then its rows).
class InflationField {
 public:
  /// `V` (millimetres) and `F`: the mesh the middle surface and the chords' ends are looked up
  /// on (a depth buffer of its nearest and farthest surface). The camera must be orthographic.
  static Status Create(const InflationShape& shape, const Eigen::MatrixXd& V,
                       const Eigen::MatrixXi& F, const Camera& camera,
                       const InflationOptions& options, InflationField* field);
  /// How far (mm) the model point lies inside the solid along the view direction (the smaller of
  /// its distances to the front and the back boundary); negative outside.
  double Inside(const Eigen::Vector3d& p) const;
  /// The solid's heights (mm) in front of (toward the camera) and behind the middle surface at a
  /// pixel: bilinear between cell centres, negative outside the silhouette.
  double Front(const Eigen::Vector2d& px) const { return Lookup(front_, px, outside_); }
  double Back(const Eigen::Vector2d& px) const { return Lookup(back_, px, outside_); }
  /// The fade of the move toward the silhouette's border where it lies over the surface (the
  /// smooth step of the distance to it along the chord over seam_mm; 1 elsewhere).
  double Seam(const Eigen::Vector2d& px) const { return Lookup(seam_, px, 1.0); }
  /// The middle surface's depth (Camera::Depth) at a pixel.
  double Middle(const Eigen::Vector2d& px) const { return Lookup(middle_, px, middle_outside_); }
  const Camera& camera() const { return camera_; }

 private:
  double Lookup(const std::vector<double>& h, const Eigen::Vector2d& px, double outside) const;
  // The heights and the seam's fade at cell (i, j) of the chord from row ya to row yb, its ends
  // (front, back) ha and hb mm over the surface.
  void FillCell(const InflationShape& shape, int i, int j, double ya, double yb,
                const Eigen::Vector2d& ha, const Eigen::Vector2d& hb, double blend_px,
                double seam_px);
  Camera camera_;
  double outside_ = 0;         // the heights off the silhouette: minus a cell
  double middle_outside_ = 0;  // the middle surface beyond the grid: its mean
  double mm_per_px_ = 1;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();  // pixel of cell (0, 0)'s corner
  double cell_px_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<double> front_, back_, middle_, seam_;  // nx_ * ny_, row-major, mm
};

/// What one inflation did.
struct InflationSummary {
  int moved = 0;          ///< vertices moved
  double max_out_mm = 0;  ///< the largest move outward (along the normal)
  double max_in_mm = 0;   ///< the largest move inward (a positive number)
};

/// The displacements (mm, #V x 3) that move the masked vertices of the mesh (`V` millimetres,
/// `F`) onto the field's solid along their normals; unmasked vertices, `held` ones and those the
/// solid does not reach get exact zeros.
Status ComputeInflation(const InflationField& field, const Eigen::MatrixXd& V,
                        const Eigen::MatrixXi& F, const std::vector<char>& mask,
                        const std::vector<int>& held, const InflationOptions& options,
                        Eigen::MatrixXd* displacement, InflationSummary* summary = nullptr);

}  // namespace headclone
