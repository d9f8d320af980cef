#pragma once
// Relief (Bourguignon, Chaine, Cani, Drettakis 2004, seed 002): strokes drawn in the image plane
// of a view become a region and a displacement map there, which push or pull the vertices of the
// existing surface that the view sees inside the region along their normals. Here the view is one
// of the normalized photos (its camera: PhotoCamera), the region a closed outline, and each
// stroke carries a height in mm (the paper's shading convention: a tone's distance from the
// midtone; + pulls out, - pushes in). The map is the membrane through the strokes' heights that
// is 0 on the region's border (and at the operator's pins), attenuated over a band along the
// border so that the surface blends in smoothly (the grey mask with progressive boundary
// attenuation of the paper's section 9). Precompute (ReliefField), then apply (ApplyRelief).

#include <vector>

#include "core/generic_head.h"
#include "editor/outline.h"
#include "pipeline/photo_pipeline.h"
#include "render/camera.h"

namespace headclone {

/// A stroke of the relief brush: photo pixels and its height.
struct ReliefStroke {
  std::vector<Eigen::Vector2d> points;
  double mm = 0;  ///< + pulls the surface out (along its normal), - pushes it in
  bool operator==(const ReliefStroke& o) const { return points == o.points && mm == o.mm; }
};

/// One relief: a closed region in the pixels of a normalized photo and the strokes inside it.
struct ReliefEdit {
  View view = View::kFront;             ///< kFront or kSide
  std::vector<Eigen::Vector2d> region;  ///< closed outline (the last point joins the first)
  std::vector<ReliefStroke> strokes;
  bool operator==(const ReliefEdit& o) const {
    return view == o.view && region == o.region && strokes == o.strokes;
  }
};

struct ReliefOptions {
  /// The membrane is solved on a grid over the region's bounding box, of at most this many
  /// cells along its longer side (cells are at least a photo pixel).
  int max_grid_cells = 160;
  /// Width (mm on the head) of the band along the border over which the displacement is
  /// attenuated smoothly to 0.
  double blend_mm = 3;
  /// A vertex is seen by the view when no surface lies more than this (mm) in front of it.
  double visibility_mm = 1;
  double max_height_mm = 30;  ///< strokes' heights are refused beyond this
  Status Check() const;
};

/// The displacement map of one relief in its view's pixels: the membrane (Laplace equation) on
/// the grid cells inside the region, 0 outside and at the `held` pixels (the pins), each stroke's
/// height on the cells it passes through (a later stroke over an earlier one wins), times the
/// smooth step of the distance to the border over blend_mm.
class ReliefField {
 public:
  /// `mm_per_px`: head millimetres per photo pixel (for the blend band).
  static Status Create(const ReliefEdit& edit, const std::vector<Eigen::Vector2d>& held,
                       double mm_per_px, const ReliefOptions& options, ReliefField* field);
  /// Whether `px` lies inside the region's outline.
  bool Inside(const Eigen::Vector2d& px) const;
  /// The displacement (mm) at `px`: bilinear between cell centres; 0 outside the region.
  double At(const Eigen::Vector2d& px) const;

 private:
  double Cell(int x, int y) const;
  std::vector<Eigen::Vector2d> region_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();  // pixel of cell (0, 0)'s corner
  double cell_px_ = 1;
  double blend_px_ = 0;  // the blend band's width in pixels
  int nx_ = 0, ny_ = 0;
  std::vector<double> value_;  // nx_ * ny_, row-major
};

/// What one relief did to a head.
struct ReliefSummary {
  int moved = 0;      ///< vertices moved
  int held = 0;       ///< pinned points inside the region (not moved)
  double max_mm = 0;  ///< largest displacement (signed: the one of largest magnitude)
};

/// The vertices of the feature points the operator pinned (anchored, source "operator", in either
/// view): surface edits hold them.
std::vector<int> OperatorPinnedVertices(const GenericHead& generic,
                                        const DetectedFeatures& features, int num_vertices);
/// Whether each vertex belongs to a skin or hair face: what surface edits move.
std::vector<char> SkinAndHairVertices(const Mesh& mesh);

/// Moves the vertices of `head`'s skin and hair that its view's photo camera (PhotoCamera) sees
/// inside the region along their normals by the field's value there. Feature points pinned by the
/// operator (anchored, source "operator", in either view) hold: their vertices do not move and
/// the map is 0 where they are. Other vertices (outside, turned away or hidden) are untouched, bit
/// for bit. mesh.N, when set, is recomputed.
Status ApplyRelief(const GenericHead& generic, const ReliefEdit& edit, const ReliefOptions& options,
                   PhotoHead* head, ReliefSummary* summary = nullptr);

}  // namespace headclone
