#include "editor/cross_sketch.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "editor/membrane.h"

namespace headclone {

Status CrossSketchOptions::Check() const {
  if (max_grid_cells < 8 || max_grid_cells > 2048)
    return Status::InvalidArgument("cross sketch: the grid must have 8..2048 cells along its side");
  if (!(blend_mm >= 0) || !(min_plane_deg > 0 && min_plane_deg < 90) || !(max_depth_mm > 0) ||
      !(visibility_mm > 0) || !(rim_facing > 0 && rim_facing < min_facing && min_facing < 1))
    return Status::InvalidArgument(
        "cross sketch: the blend band must not be negative, the planes' least tilt in (0, 90) "
        "degrees, the largest depth and the visibility tolerance positive, 0 < rim facing < least "
        "facing < 1");
  if (!(correction_ratio >= 0 && correction_ratio < 1) || !(similarity_ratio > 0) ||
      !(extend_mm >= 0))
    return Status::InvalidArgument(
        "cross sketch: the correction ratio must be in [0, 1), the similarity ratio positive, "
        "the extension not negative");
  return Status::Ok();
}

bool CubicCorner(const Eigen::Vector2d& d1, const Eigen::Vector2d& d2,
                 const Eigen::Vector3d& prefer, Eigen::Vector3d* t1, Eigen::Vector3d* t2,
                 Eigen::Vector3d* n) {
  if (std::abs(d1.x() * d2.y() - d1.y() * d2.x()) < 1e-9) return false;
  // The normal's projection lies in the domain Perkins' consistency leaves it (every angle of a
  // Y junction obtuse): we take its bisector, the bisector of the obtuse angle between the lines
  // (Stevens' choice, section 4.2), one way or the other (the Necker reversal).
  const Eigen::Vector2d a = d1.normalized(),
                        b = a.dot(d2) > 0 ? Eigen::Vector2d(-d2.normalized()) : d2.normalized();
  const Eigen::Vector2d bisector = (a + b).normalized();
  double best = -2;
  for (const double sign : {1.0, -1.0}) {
    const Eigen::Vector2d c = sign * bisector;
    // An orthonormal frame's projections p_i satisfy sum p_i p_i^T = I: linear in |p_i|^2.
    Eigen::Matrix3d M;
    M << a.x() * a.x(), b.x() * b.x(), c.x() * c.x(), a.x() * a.y(), b.x() * b.y(), c.x() * c.y(),
        a.y() * a.y(), b.y() * b.y(), c.y() * c.y();
    const Eigen::Vector3d w = M.colPivHouseholderQr().solve(Eigen::Vector3d(1, 0, 1));
    const Eigen::Vector2d p1 = std::sqrt(std::clamp(w[0], 0.0, 1.0)) * d1.normalized(),
                          p2 = std::sqrt(std::clamp(w[1], 0.0, 1.0)) * d2.normalized(),
                          p3 = std::sqrt(std::clamp(w[2], 0.0, 1.0)) * c;
    // Depths: the normal faces the view (away is +), and e_i . e_j = 0 gives the others.
    const double z3 = -std::max(1e-9, std::sqrt(std::max(0.0, 1 - w[2])));
    const Eigen::Vector3d e1 = Eigen::Vector3d(p1.x(), p1.y(), -p1.dot(p3) / z3).normalized(),
                          e2 = Eigen::Vector3d(p2.x(), p2.y(), -p2.dot(p3) / z3).normalized(),
                          e3 = Eigen::Vector3d(p3.x(), p3.y(), z3).normalized();
    if (e3.dot(prefer) > best) best = e3.dot(prefer), *t1 = e1, *t2 = e2, *n = e3;
  }
  return true;
}

namespace {

/// A hatching line in 3D: the image's mm (x right, y down) and the depth (mm, away).
struct Line3 {
  const Polyline2* line = nullptr;  // its pixels
  std::vector<double> depth;        // per point
  Eigen::Vector3d At(double t, double ppmm) const {
    const std::vector<double>& s = line->s;
    const size_t i =
        std::clamp<size_t>(std::upper_bound(s.begin(), s.end(), t) - s.begin(), 1, s.size() - 1);
    const double seg = s[i] - s[i - 1];
    const double f = seg > 0 ? std::clamp((t - s[i - 1]) / seg, 0.0, 1.0) : 0;
    const Eigen::Vector2d q = line->At(t) / ppmm;
    return {q.x(), q.y(), (1 - f) * depth[i - 1] + f * depth[i]};
  }
  Eigen::Vector3d Tangent(double t, double ppmm) const {
    const double h = std::min(2.0, 0.5 * line->length());
    const double a = std::clamp(t - h, 0.0, line->length() - 2 * h);
    return (At(a + 2 * h, ppmm) - At(a, ppmm)).normalized();
  }
};

/// The depths of a line's points in the plane through `anchor` with normal `m` (the image's mm
/// and depth); the plane kept at least `min_z` (the sine of the least tilt) from containing the
/// view direction.
std::vector<double> PlaneDepths(const Polyline2& line, Eigen::Vector3d m,
                                const Eigen::Vector3d& anchor, double ppmm, double min_z) {
  m.z() = (m.z() < 0 ? -1 : 1) * std::max(std::abs(m.z()), min_z);
  std::vector<double> out;
  for (const auto& q : line.p) {
    const Eigen::Vector2d d = q / ppmm - anchor.head<2>();
    out.push_back(anchor.z() - (m.x() * d.x() + m.y() * d.y()) / m.z());
  }
  return out;
}

/// The chamfer distance (cells) of every cell to the nearest `seed` cell.
std::vector<double> ChamferDistance(int nx, int ny, const std::vector<char>& seed) {
  const double inf = std::numeric_limits<double>::infinity(), r2 = std::sqrt(2.0);
  std::vector<double> d(seed.size(), inf);
  for (size_t c = 0; c < seed.size(); ++c)
    if (seed[c]) d[c] = 0;
  auto relax = [&](int x, int y, int dx, int dy, double w) {
    const int u = x + dx, v = y + dy;
    if (u < 0 || v < 0 || u >= nx || v >= ny) return;
    d[y * nx + x] = std::min(d[y * nx + x], d[v * nx + u] + w);
  };
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      relax(x, y, -1, 0, 1), relax(x, y, 0, -1, 1), relax(x, y, -1, -1, r2), relax(x, y, 1, -1, r2);
  for (int y = ny - 1; y >= 0; --y)
    for (int x = nx - 1; x >= 0; --x)
      relax(x, y, 1, 0, 1), relax(x, y, 0, 1, 1), relax(x, y, 1, 1, r2), relax(x, y, -1, 1, r2);
  return d;
}

/// The surface's depth near cell (x, y) (the nearest cell with a surface within 2), and its
/// normal there from the depths two cells either side (the image's mm and depth, facing the
/// view; (0, 0, -1) where they are missing).
bool SurfaceAt(const DepthWindow& depth, int x, int y, double cell_mm, double* z,
               Eigen::Vector3d* normal) {
  *z = std::numeric_limits<double>::infinity();
  for (int r = 0; r <= 2 && !std::isfinite(*z); ++r)
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (!std::isfinite(*z) && std::isfinite(depth.Near(x + dx, y + dy)))
          *z = depth.Near(x + dx, y + dy);
  const double zx = depth.Near(x + 2, y) - depth.Near(x - 2, y),
               zy = depth.Near(x, y + 2) - depth.Near(x, y - 2);
  *normal = std::isfinite(zx) && std::isfinite(zy)
                ? Eigen::Vector3d(zx / (4 * cell_mm), zy / (4 * cell_mm), -1).normalized()
                : Eigen::Vector3d(0, 0, -1);
  return std::isfinite(*z);
}

/// The cells of the field's grid.
struct Grid {
  Eigen::Vector2d origin;  // pixel of cell (0, 0)'s corner
  double cell = 1;
  int nx = 0, ny = 0;
  bool CellOf(const Eigen::Vector2d& p, int* x, int* y) const {
    *x = static_cast<int>(std::floor((p.x() - origin.x()) / cell));
    *y = static_cast<int>(std::floor((p.y() - origin.y()) / cell));
    return *x >= 0 && *y >= 0 && *x < nx && *y < ny;
  }
};

/// The sketch's depth per cell (NaN where no rib passes): every rib of a group in the plane
/// orthogonal to the other backbone's 3D tangent where it crosses it, through its point there;
/// the two groups' means averaged.
std::vector<double> SketchDepths(const std::vector<HatchLine> ribs[2], const Line3 back[2],
                                 const Grid& grid, double ppmm, double min_z) {
  const int cells = grid.nx * grid.ny;
  std::vector<double> sum[2], count[2];
  for (int g = 0; g < 2; ++g) {
    sum[g].assign(cells, 0.0), count[g].assign(cells, 0.0);
    const Line3& other = back[1 - g];
    for (const HatchLine& r : ribs[g]) {
      const std::vector<double> z =
          PlaneDepths(r.line, other.Tangent(r.at, ppmm), other.At(r.at, ppmm), ppmm, min_z);
      for (size_t i = 0; i < z.size(); ++i) {
        int x = 0, y = 0;
        if (!grid.CellOf(r.line.p[i], &x, &y)) continue;
        sum[g][y * grid.nx + x] += z[i], count[g][y * grid.nx + x] += 1;
      }
    }
  }
  std::vector<double> out(cells, std::numeric_limits<double>::quiet_NaN());
  for (int c = 0; c < cells; ++c) {
    double z = 0, k = 0;
    for (int g = 0; g < 2; ++g)
      if (count[g][c] > 0) z += sum[g][c] / count[g][c], k += 1;
    if (k > 0) out[c] = z / k;
  }
  return out;
}

/// Whether the surface at cell (x, y) faces the view with at least `facing` of its normal along
/// it (from the depths of the neighbouring cells).
bool Facing(const DepthWindow& depth, int x, int y, double cell_mm, double facing) {
  const double zx = (depth.Near(x + 1, y) - depth.Near(x - 1, y)) / (2 * cell_mm),
               zy = (depth.Near(x, y + 1) - depth.Near(x, y - 1)) / (2 * cell_mm);
  return std::isfinite(zx) && std::isfinite(zy) && 1 / std::sqrt(1 + zx * zx + zy * zy) >= facing;
}

/// The field's cells: the patch (the sketch is there, the head faces the view and the sketch is
/// near it: fixed at their displacement, index -2), the band within blend_mm of it (unknown, 0;
/// fixed at 0 where the head turns away or is not, and at the held pixels), 0 beyond (-1).
void Patch(const std::vector<double>& sketch, const DepthWindow& depth, const Grid& grid,
           const std::vector<Eigen::Vector2d>& held, double ppmm, const CrossSketchOptions& options,
           std::vector<int>* index, std::vector<double>* value) {
  const int cells = grid.nx * grid.ny;
  const double cell_mm = grid.cell / ppmm;
  index->assign(cells, -1);
  value->assign(cells, 0.0);
  std::vector<char> patch(cells, 0);
  for (int c = 0; c < cells; ++c) {
    const int x = c % grid.nx, y = c / grid.nx;
    const double d = sketch[c] - depth.Near(x, y);
    if (!(std::abs(d) <= options.max_depth_mm) || !Facing(depth, x, y, cell_mm, options.min_facing))
      continue;
    patch[c] = 1, (*index)[c] = -2, (*value)[c] = d;
  }
  const std::vector<double> dist = ChamferDistance(grid.nx, grid.ny, patch);
  for (int c = 0; c < cells; ++c) {
    if (patch[c] || !(dist[c] * cell_mm < options.blend_mm)) continue;
    // The band; where the head turns away (or is not), its outline holds: 0.
    const int x = c % grid.nx, y = c / grid.nx;
    const bool seen =
        std::isfinite(depth.Near(x, y)) && Facing(depth, x, y, cell_mm, options.rim_facing);
    (*index)[c] = seen ? 0 : -2;
  }
  for (const auto& p : held) {
    int x = 0, y = 0;
    if (grid.CellOf(p, &x, &y)) (*index)[y * grid.nx + x] = -2, (*value)[y * grid.nx + x] = 0;
  }
}

/// From the camera's frame (x right, y down, depth away) to the model's.
Eigen::Vector3d ToModel(const Camera& cam, const Eigen::Vector3d& v) {
  return (v.x() * cam.rotation.row(0) - v.y() * cam.rotation.row(1) - v.z() * cam.rotation.row(2))
      .transpose();
}

}  // namespace

Status CrossSketchField::Create(const std::vector<std::vector<Eigen::Vector2d>>& strokes,
                                const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                const Camera& camera, const std::vector<Eigen::Vector2d>& held,
                                const CrossSketchOptions& options, CrossSketchField* field) {
  if (Status s = options.Check(); !s.ok()) return s;
  if (!camera.orthographic || !(camera.pixels_per_unit > 0))
    return Status::InvalidArgument("cross sketch: the camera must be orthographic");
  const double ppmm = camera.pixels_per_unit;
  CrossSketchField f;
  f.camera_ = camera;
  f.hatching_ = BuildHatching(
      strokes, {options.correction_ratio, options.similarity_ratio, options.extend_mm * ppmm});
  const Hatching& h = f.hatching_;
  if (!h.crossed) {
    *field = std::move(f);
    return Status::Ok();
  }
  // The grid: over the ribs of both groups (a pixel apart), with the blend band round them.
  std::vector<HatchLine> ribs[2] = {Ribs(h, 0, 1.0), Ribs(h, 1, 1.0)};
  Eigen::Vector2d lo = h.crossing, hi = h.crossing;
  for (const auto& group : ribs)
    for (const HatchLine& r : group)
      for (const auto& q : r.line.p) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const double blend_px = options.blend_mm * ppmm;
  f.cell_px_ = std::max(1.0, ((hi - lo).maxCoeff() + 2 * blend_px) / options.max_grid_cells);
  f.origin_ = lo - Eigen::Vector2d::Constant(blend_px + 2 * f.cell_px_);
  f.nx_ = static_cast<int>(std::ceil((hi.x() - f.origin_.x() + blend_px) / f.cell_px_)) + 2;
  f.ny_ = static_cast<int>(std::ceil((hi.y() - f.origin_.y() + blend_px) / f.cell_px_)) + 2;
  const DepthWindow depth(V, F, camera, f.origin_, f.cell_px_, f.nx_, f.ny_);
  const Grid grid{f.origin_, f.cell_px_, f.nx_, f.ny_};
  // The corner at the backbones' crossing, its depth the surface's.
  int cx = 0, cy = 0;
  grid.CellOf(h.crossing, &cx, &cy);
  double zx = 0;
  Eigen::Vector3d prefer, t1, t2, n;
  if (!SurfaceAt(depth, cx, cy, f.cell_px_ / ppmm, &zx, &prefer))
    return Status::InvalidArgument("cross sketch: the strokes cross off the head");
  const HatchLine &b0 = h.group[0][0], &b1 = h.group[1][0];
  // The drawn directions at the crossing: lines fitted 12 pixels either side (the hand's jitter).
  if (!CubicCorner(b0.line.FittedTangent(b0.root, 12), b1.line.FittedTangent(b1.root, 12), prefer,
                   &t1, &t2, &n))
    return Status::InvalidArgument("cross sketch: the strokes are parallel where they cross");
  f.normal_ = ToModel(camera, n);
  f.surface_normal_ = ToModel(camera, prefer);
  // The backbones: each in the plane orthogonal to the other's tangent, through the crossing.
  const double min_z = std::sin(options.min_plane_deg * M_PI / 180);
  const Eigen::Vector3d x3(h.crossing.x() / ppmm, h.crossing.y() / ppmm, zx);
  const Line3 back[2] = {{&b0.line, PlaneDepths(b0.line, t2, x3, ppmm, min_z)},
                         {&b1.line, PlaneDepths(b1.line, t1, x3, ppmm, min_z)}};
  // The patch and its band, then the membrane through them.
  std::vector<int> index;
  Patch(SketchDepths(ribs, back, grid, ppmm, min_z), depth, grid, held, ppmm, options, &index,
        &f.value_);
  if (!SolveMembrane(f.nx_, f.ny_, &index, &f.value_))
    return Status::ProcessingError("cross sketch: the blend could not be solved");
  f.depth_.emplace(depth);
  *field = std::move(f);
  return Status::Ok();
}

double CrossSketchField::Cell(int x, int y) const {
  if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return 0;
  return value_[static_cast<size_t>(y) * nx_ + x];
}

double CrossSketchField::At(const Eigen::Vector2d& px) const {
  if (value_.empty()) return 0;
  const Eigen::Vector2d g = (px - origin_) / cell_px_ - Eigen::Vector2d::Constant(0.5);
  const int x = static_cast<int>(std::floor(g.x())), y = static_cast<int>(std::floor(g.y()));
  const double fx = g.x() - x, fy = g.y() - y;
  return (1 - fy) * ((1 - fx) * Cell(x, y) + fx * Cell(x + 1, y)) +
         fy * ((1 - fx) * Cell(x, y + 1) + fx * Cell(x + 1, y + 1));
}

Status ComputeCrossSketch(const CrossSketchField& field, const Eigen::MatrixXd& V,
                          const Eigen::MatrixXi& F, const std::vector<char>& mask,
                          const std::vector<int>& held, const CrossSketchOptions& options,
                          Eigen::MatrixXd* displacement, CrossSketchSummary* summary) {
  if (static_cast<int>(mask.size()) != V.rows())
    return Status::InvalidArgument("cross sketch: the vertex mask does not match the mesh");
  CrossSketchSummary sum;
  const Hatching& h = field.hatching();
  sum.crossed = h.crossed;
  for (size_t k = 0; k < h.stroke_group.size(); ++k) {
    if (h.stroke_group[k] >= 0) ++sum.groups[h.stroke_group[k]];
    sum.corrections += h.correction[k];
  }
  sum.normal = field.normal(), sum.surface_normal = field.surface_normal();
  *displacement = Eigen::MatrixXd::Zero(V.rows(), 3);
  if (field.depth()) {
    std::vector<char> fixed(V.rows(), 0);
    for (const int v : held)
      if (v >= 0 && v < V.rows()) fixed[v] = 1;
    const Camera& cam = field.camera();
    const Eigen::MatrixXd N = ComputeVertexNormals(V, F);
    const Eigen::Vector3d toward = cam.rotation.row(2).transpose();  // toward the camera
    for (int v = 0; v < V.rows(); ++v) {
      if (!mask[v] || fixed[v]) continue;
      const Eigen::Vector3d p = V.row(v).transpose();
      const Eigen::Vector2d px = cam.Project(p);
      const double d = field.At(px);
      if (d == 0 || N.row(v).dot(toward) <= 0) continue;
      if (cam.Depth(p) > field.depth()->Around(px) + options.visibility_mm) continue;  // hidden
      const double move = d;
      displacement->row(v) = -move * toward.transpose();
      ++sum.moved;
      if (std::abs(move) > std::abs(sum.max_mm)) sum.max_mm = move;
    }
  }
  if (summary) *summary = sum;
  return Status::Ok();
}

}  // namespace headclone
