#pragma once
// CrossSketch (Andre, Saito, Nakajima 2007, seed 001) as an edit of an existing surface: a few
// strokes drawn in a view's image plane (orthographic) make a grid of co-planar hatching lines
// (editor/hatching.h: two groups, their backbones, the ribs between the strokes); where the two
// backbones cross, the normal is estimated from their drawn directions as the corner of a cube
// (section 4.2: Perkins' cubic corner, two drawn lines taken as two orthogonal edges, the third,
// the normal, the bisector of the domain where it can lie; the Necker reversal resolved by the
// surface's own normal there), its depth the surface's; each backbone is then the planar curve
// in the plane the normal and its own tangent span (orthogonal to the other backbone's tangent),
// and every hatching line of a group lies in the plane orthogonal to the other backbone's 3D
// tangent where it crosses it, through that backbone's point (4.3). Where the lines of the two
// groups meet, their depths are averaged (the paper's shape); the difference from the surface's
// depth is the patch's displacement along the view direction (where the surface faces the view
// and the sketch stays near it), carried (a membrane) over the band that blends it into the
// unchanged surface, and held at 0 at held points (the operator's pins) and where the surface
// turns away from the view (its outline).
// Short strokes make a small grid (local detail), long ones a large one (the region reshaped).
//
// Plain inputs: strokes in a camera's pixels, the camera (orthographic, millimetres), a mesh, a
// vertex mask and held vertices; out: vertex displacements. Precompute (CrossSketchField), then
// apply (ComputeCrossSketch).

#include <optional>
#include <vector>

#include "core/mesh.h"
#include "core/status.h"
#include "editor/depth_window.h"
#include "editor/hatching.h"
#include "render/camera.h"

namespace headclone {

struct CrossSketchOptions {
  /// The depth field is tabulated on a grid over the patch of at most this many cells along its
  /// longer side (cells at least a pixel); ribs are interpolated a cell apart.
  int max_grid_cells = 160;
  /// Width (mm) of the band round the grid's lines over which the displacement blends to 0.
  double blend_mm = 6;
  /// A hatching line's plane is kept at least this far (degrees) from containing the view
  /// direction (where the drawn crossing is near a right angle), so that its depth stays finite.
  double min_plane_deg = 10;
  /// The patch is where the sketched surface lies within this (mm) of the head along the view
  /// and the head faces the view (below): beyond, the sketch has left the head (a corner drawn
  /// over its outline), and the displacement blends out there as at the border.
  double max_depth_mm = 30;
  /// ... where the head's normal has at least this part along the view (0.3: within 72 degrees).
  double min_facing = 0.3;
  /// Where the head's normal has less than this part along the view (or there is no head), the
  /// displacement is 0: the head's outline in the view holds, and what turns away from the view
  /// is not sheared along it.
  double rim_facing = 0.1;
  /// A stroke shorter than this times its group's mean length is a correction (section 6.3).
  double correction_ratio = 0.3;
  /// A stroke that crosses none is in the first group when its translated Hausdorff distance to
  /// it is under this times its length (section 5.4), else in the second.
  double similarity_ratio = 0.25;
  /// How far (mm) a stroke is extended by its end curvature to meet the other group's backbone.
  double extend_mm = 40;
  /// A vertex is seen by the view when no surface lies more than this (mm) in front of it.
  double visibility_mm = 1;
  Status Check() const;
};

/// The cubic corner of two drawn directions (unit 2D vectors in the image plane, x right, y down)
/// with the normal's candidate nearer `prefer` (3D, the image's x, y and the depth away from the
/// view; it faces the view): the two orthogonal 3D tangents t1, t2 whose projections lie along
/// d1, d2 and the normal n, all unit, n facing the view (its depth component negative). False
/// when the directions are parallel.
bool CubicCorner(const Eigen::Vector2d& d1, const Eigen::Vector2d& d2,
                 const Eigen::Vector3d& prefer, Eigen::Vector3d* t1, Eigen::Vector3d* t2,
                 Eigen::Vector3d* n);

/// The displacement of a cross sketch in its view: along the view direction, on a grid of the
/// image plane.
class CrossSketchField {
 public:
  /// `strokes`: pixels of `camera` (orthographic, its unit the mesh's mm), in drawing order.
  /// `V`, `F`: the surface (its depth buffer); `held`: pixels where the displacement is 0.
  static Status Create(const std::vector<std::vector<Eigen::Vector2d>>& strokes,
                       const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Camera& camera,
                       const std::vector<Eigen::Vector2d>& held, const CrossSketchOptions& options,
                       CrossSketchField* field);
  /// The displacement (mm, + away from the camera) at a pixel: bilinear between cell centres, 0
  /// off the grid.
  double At(const Eigen::Vector2d& px) const;
  /// Whether the backbones cross (else the field is 0: the sketch needs a crossing stroke).
  bool crossed() const { return hatching_.crossed; }
  const Hatching& hatching() const { return hatching_; }
  /// The normal estimated at the backbones' crossing and the surface's there, in the model's
  /// frame (unit, facing the camera).
  const Eigen::Vector3d& normal() const { return normal_; }
  const Eigen::Vector3d& surface_normal() const { return surface_normal_; }
  /// The crossing's pixel.
  const Eigen::Vector2d& crossing() const { return hatching_.crossing; }
  const Camera& camera() const { return camera_; }
  /// The surface's depth buffer over the grid (null when the backbones do not cross).
  const DepthWindow* depth() const { return depth_ ? &*depth_ : nullptr; }

 private:
  double Cell(int x, int y) const;
  Hatching hatching_;
  Camera camera_;
  Eigen::Vector3d normal_ = Eigen::Vector3d::Zero(), surface_normal_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();  // pixel of cell (0, 0)'s corner
  double cell_px_ = 1;
  int nx_ = 0, ny_ = 0;
  std::vector<double> value_;  // nx_ * ny_, row-major, mm
  std::optional<DepthWindow> depth_;
};

/// What one cross sketch did.
struct CrossSketchSummary {
  bool crossed = false;    ///< the backbones cross
  int groups[2] = {0, 0};  ///< hatching strokes in each group (corrections included)
  int corrections = 0;
  int moved = 0;      ///< vertices moved
  double max_mm = 0;  ///< the largest move (signed: + away from the camera)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< at the crossing (model frame)
  Eigen::Vector3d surface_normal = Eigen::Vector3d::Zero();
};

/// The displacements (mm, #V x 3) that move the masked vertices the field's camera sees (facing
/// it, nothing more than visibility_mm in front) along the view direction by the field; others
/// and `held` vertices get exact zeros.
Status ComputeCrossSketch(const CrossSketchField& field, const Eigen::MatrixXd& V,
                          const Eigen::MatrixXi& F, const std::vector<char>& mask,
                          const std::vector<int>& held, const CrossSketchOptions& options,
                          Eigen::MatrixXd* displacement, CrossSketchSummary* summary = nullptr);

}  // namespace headclone
