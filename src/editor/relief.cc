#include "editor/relief.h"

#include "editor/depth_window.h"
#include "editor/membrane.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace headclone {

Status ReliefOptions::Check() const {
  if (max_grid_cells < 8 || max_grid_cells > 2048)
    return Status::InvalidArgument("relief: the grid must have 8..2048 cells along its side");
  if (!(blend_mm >= 0) || !(visibility_mm > 0) || !(max_height_mm > 0))
    return Status::InvalidArgument(
        "relief: the blend band must not be negative, the visibility tolerance and the largest "
        "height must be positive");
  return Status::Ok();
}

Status ReliefField::Create(const ReliefEdit& edit, const std::vector<Eigen::Vector2d>& held,
                           double mm_per_px, const ReliefOptions& options, ReliefField* field) {
  Status s = options.Check();
  if (!s.ok()) return s;
  if (edit.region.size() < 3) return Status::InvalidArgument("relief: the region needs 3 points");
  if (!(mm_per_px > 0)) return Status::InvalidArgument("relief: no scale from pixels to mm");
  for (const ReliefStroke& st : edit.strokes)
    if (!(std::abs(st.mm) <= options.max_height_mm) || st.points.empty())
      return Status::InvalidArgument("relief: a stroke is empty or higher than " +
                                     std::to_string(options.max_height_mm) + " mm");
  ReliefField f;
  f.region_ = edit.region;
  Eigen::Vector2d lo = edit.region[0], hi = edit.region[0];
  for (const auto& p : edit.region) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  f.cell_px_ = std::max(1.0, (hi - lo).maxCoeff() / options.max_grid_cells);
  // One cell of margin all round: the cells outside the outline are the border's zeros.
  f.origin_ = lo - Eigen::Vector2d::Constant(f.cell_px_);
  f.nx_ = static_cast<int>(std::ceil((hi.x() - f.origin_.x()) / f.cell_px_)) + 1;
  f.ny_ = static_cast<int>(std::ceil((hi.y() - f.origin_.y()) / f.cell_px_)) + 1;
  const int n = f.nx_ * f.ny_;
  // Per cell: -1 outside (0), -2 fixed (its value set), otherwise the unknown's index.
  std::vector<int> index(n, -1);
  f.value_.assign(n, 0.0);
  auto centre = [&](int x, int y) {
    return Eigen::Vector2d(f.origin_ + f.cell_px_ * Eigen::Vector2d(x + 0.5, y + 0.5));
  };
  for (int y = 0; y < f.ny_; ++y)
    for (int x = 0; x < f.nx_; ++x)
      if (InsidePolygon(f.region_, centre(x, y))) index[y * f.nx_ + x] = 0;
  auto cell_of = [&](const Eigen::Vector2d& p) {
    const int x = static_cast<int>(std::floor((p.x() - f.origin_.x()) / f.cell_px_)),
              y = static_cast<int>(std::floor((p.y() - f.origin_.y()) / f.cell_px_));
    return x < 0 || y < 0 || x >= f.nx_ || y >= f.ny_ ? -1 : y * f.nx_ + x;
  };
  auto fix = [&](const Eigen::Vector2d& p, double v) {
    const int c = cell_of(p);
    if (c >= 0 && index[c] != -1) index[c] = -2, f.value_[c] = v;
  };
  for (const ReliefStroke& st : edit.strokes) {
    fix(st.points[0], st.mm);
    for (size_t i = 1; i < st.points.size(); ++i) {
      const Eigen::Vector2d a = st.points[i - 1], b = st.points[i];
      const int k = std::max(1, static_cast<int>(std::ceil(2 * (b - a).norm() / f.cell_px_)));
      for (int j = 1; j <= k; ++j) fix(a + (b - a) * j / k, st.mm);
    }
  }
  for (const auto& p : held) fix(p, 0.0);
  // The membrane through the fixed cells.
  if (!SolveMembrane(f.nx_, f.ny_, &index, &f.value_))
    return Status::ProcessingError("relief: the membrane could not be solved");
  // The blend band: the smooth step of the distance to the border, applied per query (At).
  f.blend_px_ = options.blend_mm / mm_per_px;
  *field = std::move(f);
  return Status::Ok();
}

bool ReliefField::Inside(const Eigen::Vector2d& px) const { return InsidePolygon(region_, px); }

double ReliefField::Cell(int x, int y) const {
  if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return 0;
  return value_[static_cast<size_t>(y) * nx_ + x];
}

double ReliefField::At(const Eigen::Vector2d& px) const {
  if (!Inside(px)) return 0;
  const Eigen::Vector2d g = (px - origin_) / cell_px_ - Eigen::Vector2d::Constant(0.5);
  const int x = static_cast<int>(std::floor(g.x())), y = static_cast<int>(std::floor(g.y()));
  const double fx = g.x() - x, fy = g.y() - y;
  const double u = (1 - fy) * ((1 - fx) * Cell(x, y) + fx * Cell(x + 1, y)) +
                   fy * ((1 - fx) * Cell(x, y + 1) + fx * Cell(x + 1, y + 1));
  if (!(blend_px_ > 0)) return u;
  const double t = std::min(1.0, DistanceToOutline(region_, px) / blend_px_);
  return u * t * t * (3 - 2 * t);
}

std::vector<int> OperatorPinnedVertices(const GenericHead& generic,
                                        const DetectedFeatures& features, int num_vertices) {
  std::vector<int> out;
  for (size_t i = 0; i < generic.points.size() && i < features.points.size(); ++i) {
    bool pin = false;
    for (View v : {View::kFront, View::kSide}) {
      const ViewPoint& vp = features.points[i].view(v);
      pin |= vp.anchored && vp.source == PointSource::kOperator;
    }
    const int vertex = generic.points[i].vertex;
    if (pin && vertex >= 0 && vertex < num_vertices) out.push_back(vertex);
  }
  return out;
}

std::vector<char> SkinAndHairVertices(const Mesh& mesh) {
  const int skin = mesh.FindPart("skin"), hair = mesh.FindPart("hair");
  std::vector<char> movable(mesh.num_vertices(), 0);
  for (int f = 0; f < mesh.num_faces(); ++f)
    if (mesh.face_part(f) == skin || mesh.face_part(f) == hair)
      for (int k = 0; k < 3; ++k) movable[mesh.F(f, k)] = 1;
  return movable;
}

Status ApplyRelief(const GenericHead& generic, const ReliefEdit& edit, const ReliefOptions& options,
                   PhotoHead* head, ReliefSummary* summary) {
  if (edit.view != View::kFront && edit.view != View::kSide)
    return Status::InvalidArgument("relief: a region is drawn in the front or the side photo");
  if (edit.view == View::kSide && !head->photos.has_side)
    return Status::InvalidArgument("relief: the region is in the side photo, and there is none");
  Mesh& mesh = head->mesh;
  const Camera cam = PhotoCamera(*head, edit.view);
  const Eigen::MatrixXd P = head->to_generic.Invert(mesh.V);  // HeadInPhotoFrame
  const double mm_per_px = head->to_generic.scale / cam.pixels_per_unit;
  // The pins: their vertices hold, and the map is 0 where they are.
  std::vector<char> pinned(mesh.num_vertices(), 0);
  std::vector<Eigen::Vector2d> held;
  ReliefSummary sum;
  for (const int vertex : OperatorPinnedVertices(generic, head->features, mesh.num_vertices())) {
    pinned[vertex] = 1;
    const Eigen::Vector2d px = cam.Project(P.row(vertex).transpose());
    held.push_back(px);
    if (InsidePolygon(edit.region, px)) ++sum.held;
  }
  ReliefField field;
  Status s = ReliefField::Create(edit, held, mm_per_px, options, &field);
  if (!s.ok()) return s;
  // What moves: skin and hair, seen by the view (facing it, nothing in front) inside the region.
  const std::vector<char> movable = SkinAndHairVertices(mesh);
  Eigen::Vector2d lo = edit.region[0], hi = edit.region[0];
  for (const auto& p : edit.region) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const int x0 = static_cast<int>(std::floor(lo.x())) - 1,
            y0 = static_cast<int>(std::floor(lo.y())) - 1,
            x1 = static_cast<int>(std::ceil(hi.x())) + 1,
            y1 = static_cast<int>(std::ceil(hi.y())) + 1;
  const DepthWindow depth(P, mesh.F, cam, Eigen::Vector2d(x0, y0), 1, x1 - x0 + 1, y1 - y0 + 1);
  const Eigen::MatrixXd N = ComputeVertexNormals(mesh.V, mesh.F);
  const Eigen::Vector3d toward = cam.rotation.row(2).transpose();           // toward the camera
  const double tolerance = options.visibility_mm / head->to_generic.scale;  // photo frame units
  std::vector<std::pair<int, double>> moves;  // precomputed, then applied
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (!movable[v] || pinned[v]) continue;
    const Eigen::Vector3d p = P.row(v).transpose();
    const Eigen::Vector2d px = cam.Project(p);
    if (!field.Inside(px) || N.row(v).dot(toward.transpose()) <= 0) continue;
    if (cam.Depth(p) > depth.Around(px) + tolerance) continue;  // hidden
    const double d = field.At(px);
    if (d != 0) moves.emplace_back(v, d);
  }
  for (const auto& [v, d] : moves) {
    mesh.V.row(v) += d * N.row(v);
    if (std::abs(d) > std::abs(sum.max_mm)) sum.max_mm = d;
  }
  sum.moved = static_cast<int>(moves.size());
  if (mesh.N.rows() == mesh.num_vertices() && !moves.empty())
    mesh.N = ComputeVertexNormals(mesh.V, mesh.F);
  if (summary) *summary = sum;
  return Status::Ok();
}

}  // namespace headclone
