#include "editor/inflation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "editor/depth_window.h"
#include "editor/outline.h"

namespace headclone {

namespace {

double SmoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

/// Where the vertical line at `x` crosses the outline, sorted: its chords are the pairs.
std::vector<double> VerticalCrossings(const std::vector<Eigen::Vector2d>& outline, double x) {
  std::vector<double> y;
  for (size_t i = 0, j = outline.size() - 1; i < outline.size(); j = i++) {
    const Eigen::Vector2d &a = outline[i], &b = outline[j];
    if ((a.x() > x) != (b.x() > x))
      y.push_back(a.y() + (x - a.x()) * (b.y() - a.y()) / (b.x() - a.x()));
  }
  std::sort(y.begin(), y.end());
  return y;
}

/// The middle surface: halfway between the nearest and the farthest surface at each cell where
/// there is one, carried along the columns to the cells with none (above and below the surface,
/// from the nearest cell of the column that has it), then along the rows to the columns with
/// none. False when no cell has a surface.
bool MiddleSurface(const DepthWindow& depth, int nx, int ny, std::vector<double>* middle) {
  middle->assign(static_cast<size_t>(nx) * ny, std::numeric_limits<double>::quiet_NaN());
  auto at = [&](int x, int y) -> double& { return (*middle)[static_cast<size_t>(y) * nx + x]; };
  std::vector<int> have;  // the columns with a surface
  for (int x = 0; x < nx; ++x) {
    int last = -1;
    for (int y = 0; y < ny; ++y) {
      if (!std::isfinite(depth.Near(x, y))) continue;
      at(x, y) = 0.5 * (depth.Near(x, y) + depth.Far(x, y));
      for (int k = last < 0 ? 0 : (last + y + 1) / 2; k < y; ++k) at(x, k) = at(x, y);
      for (int k = last + 1; last >= 0 && k < (last + y + 1) / 2; ++k) at(x, k) = at(x, last);
      last = y;
    }
    if (last < 0) continue;
    for (int k = last + 1; k < ny; ++k) at(x, k) = at(x, last);
    have.push_back(x);
  }
  if (have.empty()) return false;
  for (int x = 0, i = 0; x < nx; ++x) {
    while (i + 1 < static_cast<int>(have.size()) &&
           std::abs(have[i + 1] - x) <= std::abs(have[i] - x))
      ++i;
    if (have[i] != x)
      for (int y = 0; y < ny; ++y) at(x, y) = at(have[i], y);
  }
  return true;
}

/// The solid's height on a chord at t (0 at its first end, 1 at its second), the chord `length`
/// mm long with its ends `ha`, `hb` mm over the surface (0: off it): the larger of the round
/// cross-section about the middle and the quarter from each end over the surface.
double ChordHeight(const InflationProfile& f, double t, double length, double ha, double hb) {
  double h = 0.5 * length * f.At(std::abs(2 * t - 1));
  if (ha > 0) h = std::max(h, ha * f.At(t));
  if (hb > 0) h = std::max(h, hb * f.At(1 - t));
  return h;
}

}  // namespace

double InflationProfile::At(double s) const {
  s = std::clamp(s, 0.0, 1.0);
  if (points.empty()) return std::sqrt(std::max(0.0, 1 - s * s));
  if (s <= points.front().x()) return points.front().y();
  for (size_t i = 1; i < points.size(); ++i) {
    const Eigen::Vector2d &a = points[i - 1], &b = points[i];
    if (s <= b.x())
      return b.x() > a.x() ? a.y() + (s - a.x()) / (b.x() - a.x()) * (b.y() - a.y()) : b.y();
  }
  return points.back().y();
}

Status InflationOptions::Check() const {
  if (max_grid_cells < 8 || max_grid_cells > 4096)
    return Status::InvalidArgument("inflation: the grid must have 8..4096 cells along its side");
  if (!(blend_mm >= 0) || !(reach_mm > 0) || !(step_mm > 0) || step_mm > reach_mm ||
      !(pin_blend_mm >= 0) || !(seam_mm >= 0) || !(rim_mm > 0) || !(surface_mm >= 0) ||
      !(max_profile_height > 0))
    return Status::InvalidArgument(
        "inflation: the reach, the step (at most the reach), the rim and the largest profile "
        "height must be positive, the blend bands, the seam and the surface tolerance not "
        "negative");
  if (!(grazing_from >= 0 && grazing_from < 1))
    return Status::InvalidArgument("inflation: grazing_from must be in [0, 1)");
  return Status::Ok();
}

Status CheckProfile(const InflationProfile& profile, const InflationOptions& options) {
  const std::vector<Eigen::Vector2d>& p = profile.points;
  if (p.empty()) return Status::Ok();
  if (p.size() < 2 || p.back() != Eigen::Vector2d(1, 0))
    return Status::InvalidArgument("inflation: a profile needs 2 samples and ends at (1, 0)");
  for (size_t i = 0; i < p.size(); ++i) {
    if (!(p[i].x() >= 0 && p[i].x() <= 1) || !(p[i].y() >= 0) ||
        !(p[i].y() <= options.max_profile_height) || (i > 0 && !(p[i].x() >= p[i - 1].x())))
      return Status::InvalidArgument(
          "inflation: a profile's s must increase in [0, 1], its heights lie in [0, " +
          std::to_string(options.max_profile_height) + "]");
  }
  return Status::Ok();
}

Status ProfileFromSketch(const std::vector<Eigen::Vector2d>& stroke,
                         const InflationOptions& options, InflationProfile* profile) {
  if (stroke.size() < 2 || !(std::abs(stroke.back().x() - stroke.front().x()) >= 5))
    return Status::InvalidArgument(
        "a profile curve runs sideways from the border to the middle (5 pixels wide at least)");
  const Eigen::Vector2d a = stroke.front();
  const double width = std::abs(stroke.back().x() - a.x());
  std::vector<Eigen::Vector2d> q;  // (s, height)
  for (const auto& p : stroke)
    q.emplace_back(1 - std::abs(p.x() - a.x()) / width,
                   std::clamp((a.y() - p.y()) / width, 0.0, options.max_profile_height));
  constexpr int kSamples = 33;
  InflationProfile out;
  for (int k = 0; k < kSamples; ++k) {
    const double s = static_cast<double>(k) / (kSamples - 1);
    double h = -1;
    for (size_t i = 1; i < q.size(); ++i) {
      const double s0 = std::min(q[i - 1].x(), q[i].x()), s1 = std::max(q[i - 1].x(), q[i].x());
      if (s < s0 || s > s1) continue;
      const double t = s1 > s0 ? (s - q[i - 1].x()) / (q[i].x() - q[i - 1].x()) : 0;
      h = std::max(h, q[i - 1].y() + t * (q[i].y() - q[i - 1].y()));
    }
    if (k == kSamples - 1) h = 0;  // the border
    if (h < 0) h = out.points.empty() ? 0 : out.points.back().y();
    out.points.emplace_back(s, std::round(1000 * h) / 1000);
  }
  *profile = std::move(out);
  return Status::Ok();
}

Status InflationField::Create(const InflationShape& shape, const Eigen::MatrixXd& V,
                              const Eigen::MatrixXi& F, const Camera& camera,
                              const InflationOptions& options, InflationField* field) {
  Status s = options.Check();
  if (!s.ok()) return s;
  if (shape.silhouette.size() < 3)
    return Status::InvalidArgument("inflation: the silhouette needs 3 points");
  if (!camera.orthographic || !(camera.pixels_per_unit > 0))
    return Status::InvalidArgument("inflation: the view's camera must be orthographic");
  if (!(s = CheckProfile(shape.profile, options)).ok()) return s;
  for (const LocalProfile& l : shape.local) {
    if (l.region.size() < 3)
      return Status::InvalidArgument("inflation: a local profile's region needs 3 points");
    if (!(s = CheckProfile(l.profile, options)).ok()) return s;
  }
  InflationField f;
  f.camera_ = camera;
  f.mm_per_px_ = 1 / camera.pixels_per_unit;
  Eigen::Vector2d lo = shape.silhouette[0], hi = lo;
  for (const auto& p : shape.silhouette) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  f.cell_px_ = std::max(0.25, (hi - lo).maxCoeff() / options.max_grid_cells);
  f.origin_ = lo - Eigen::Vector2d::Constant(f.cell_px_);  // one cell of margin all round
  f.nx_ = static_cast<int>(std::ceil((hi.x() - f.origin_.x()) / f.cell_px_)) + 1;
  f.ny_ = static_cast<int>(std::ceil((hi.y() - f.origin_.y()) / f.cell_px_)) + 1;
  f.outside_ = -f.cell_px_ * f.mm_per_px_;  // just below the middle surface
  f.front_.assign(static_cast<size_t>(f.nx_) * f.ny_, f.outside_);
  f.back_ = f.front_;
  f.seam_.assign(f.front_.size(), 1.0);
  const double seam_px = options.seam_mm / f.mm_per_px_;
  const DepthWindow depth(V, F, camera, f.origin_, f.cell_px_, f.nx_, f.ny_);
  if (!MiddleSurface(depth, f.nx_, f.ny_, &f.middle_))
    return Status::InvalidArgument("inflation: the silhouette is over none of the surface");
  for (const double m : f.middle_) f.middle_outside_ += m / f.middle_.size();
  const double blend_px = options.blend_mm / f.mm_per_px_;
  // How far over the surface (front, back) the chord's end at row y of column i lies, looked up
  // half a cell inside the chord (`inward`: +1 down, -1 up).
  auto end_heights = [&](int i, double y, int inward) {
    const int j = static_cast<int>(std::floor((y - f.origin_.y()) / f.cell_px_ + 0.5 * inward));
    const double n = depth.Near(i, j), r = depth.Far(i, j);
    const double mid = f.middle_[static_cast<size_t>(std::clamp(j, 0, f.ny_ - 1)) * f.nx_ + i];
    const double front = std::isfinite(n) ? mid - n : 0, back = std::isfinite(r) ? r - mid : 0;
    return Eigen::Vector2d(front >= options.surface_mm ? front : 0,
                           back >= options.surface_mm ? back : 0);
  };
  for (int i = 0; i < f.nx_; ++i) {
    const double x = f.origin_.x() + f.cell_px_ * (i + 0.5);
    const std::vector<double> cross = VerticalCrossings(shape.silhouette, x);
    for (size_t k = 0; k + 1 < cross.size(); k += 2) {
      const double ya = cross[k], yb = cross[k + 1];
      if (!(yb > ya)) continue;
      const Eigen::Vector2d ha = end_heights(i, ya, 1), hb = end_heights(i, yb, -1);
      const int ja = std::max(0,
                              static_cast<int>(std::ceil((ya - f.origin_.y()) / f.cell_px_ - 0.5))),
                jb =
                    std::min(f.ny_ - 1,
                             static_cast<int>(std::floor((yb - f.origin_.y()) / f.cell_px_ - 0.5)));
      for (int j = ja; j <= jb; ++j) f.FillCell(shape, i, j, ya, yb, ha, hb, blend_px, seam_px);
    }
  }
  *field = std::move(f);
  return Status::Ok();
}

void InflationField::FillCell(const InflationShape& shape, int i, int j, double ya, double yb,
                              const Eigen::Vector2d& ha, const Eigen::Vector2d& hb, double blend_px,
                              double seam_px) {
  const Eigen::Vector2d c = origin_ + cell_px_ * Eigen::Vector2d(i + 0.5, j + 0.5);
  const double t = (c.y() - ya) / (yb - ya), length = (yb - ya) * mm_per_px_;
  double front = ChordHeight(shape.profile, t, length, ha.x(), hb.x()),
         back = ChordHeight(shape.profile, t, length, ha.y(), hb.y());
  for (const LocalProfile& l : shape.local) {
    if (!InsidePolygon(l.region, c)) continue;
    const double w = blend_px > 0 ? SmoothStep(DistanceToOutline(l.region, c) / blend_px) : 1.0;
    front += w * (ChordHeight(l.profile, t, length, ha.x(), hb.x()) - front);
    back += w * (ChordHeight(l.profile, t, length, ha.y(), hb.y()) - back);
  }
  const size_t k = static_cast<size_t>(j) * nx_ + i;
  // The fade toward an end over the surface (along the chord).
  const double from_a = ha.sum() > 0 ? c.y() - ya : 1e300,
               from_b = hb.sum() > 0 ? yb - c.y() : 1e300;
  if (seam_px > 0) seam_[k] = SmoothStep(std::min(from_a, from_b) / seam_px);
  front_[k] = front;
  back_[k] = back;
}

double InflationField::Lookup(const std::vector<double>& h, const Eigen::Vector2d& px,
                              double outside) const {
  const Eigen::Vector2d g = (px - origin_) / cell_px_ - Eigen::Vector2d::Constant(0.5);
  if (!(g.x() >= 0 && g.y() >= 0 && g.x() < nx_ - 1 && g.y() < ny_ - 1)) return outside;
  const int x = static_cast<int>(g.x()), y = static_cast<int>(g.y());
  const double fx = g.x() - x, fy = g.y() - y;
  auto at = [&](int cx, int cy) { return h[static_cast<size_t>(cy) * nx_ + cx]; };
  return (1 - fy) * ((1 - fx) * at(x, y) + fx * at(x + 1, y)) +
         fy * ((1 - fx) * at(x, y + 1) + fx * at(x + 1, y + 1));
}

double InflationField::Inside(const Eigen::Vector3d& p) const {
  const Eigen::Vector2d px = camera_.Project(p);
  const double e = Lookup(middle_, px, middle_outside_) - camera_.Depth(p);  // toward the camera
  return std::min(Front(px) - e, e + Back(px));
}

namespace {

/// Where along the line p + t n (|t| <= reach) the field's solid's boundary is: marching from
/// t = 0 outward when p is inside, inward when outside, then bisecting. False when the solid is
/// not met inward within the reach; inside with no exit, t is the reach.
bool BoundaryAlongNormal(const InflationField& field, const Eigen::Vector3d& p,
                         const Eigen::Vector3d& n, const InflationOptions& options, double* t) {
  const bool inside = field.Inside(p) > 0;
  const double dir = inside ? 1 : -1;
  double a = 0;  // last t on p's side
  for (double b = options.step_mm;; b += options.step_mm) {
    b = std::min(b, options.reach_mm);
    if ((field.Inside(p + dir * b * n) > 0) != inside) {
      for (int k = 0; k < 30; ++k) {
        const double m = 0.5 * (a + b);
        ((field.Inside(p + dir * m * n) > 0) == inside ? a : b) = m;
      }
      *t = dir * 0.5 * (a + b);
      return true;
    }
    a = b;
    if (b >= options.reach_mm) break;
  }
  *t = options.reach_mm;
  return inside;
}

}  // namespace

Status ComputeInflation(const InflationField& field, const Eigen::MatrixXd& V,
                        const Eigen::MatrixXi& F, const std::vector<char>& mask,
                        const std::vector<int>& held, const InflationOptions& options,
                        Eigen::MatrixXd* displacement, InflationSummary* summary) {
  Status s = options.Check();
  if (!s.ok()) return s;
  if (!mask.empty() && static_cast<int>(mask.size()) != V.rows())
    return Status::InvalidArgument("inflation: the vertex mask does not match the mesh");
  const Eigen::MatrixXd N = ComputeVertexNormals(V, F);
  const Eigen::Vector3d toward = field.camera().rotation.row(2).transpose();
  std::vector<char> is_held(V.rows(), 0);
  for (const int v : held)
    if (v >= 0 && v < V.rows()) is_held[v] = 1;
  const double b = options.blend_mm;
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(V.rows(), 3);
  InflationSummary sum;
  for (int v = 0; v < V.rows(); ++v) {
    if ((!mask.empty() && !mask[v]) || is_held[v]) continue;
    const Eigen::Vector3d p = V.row(v).transpose(), n = N.row(v).transpose();
    double t = 0;
    if (n.squaredNorm() == 0 || !BoundaryAlongNormal(field, p, n, options, &t)) continue;
    // The smooth union with the solid (C1 across the blend band), and the deflation of the parts
    // whose normal lies in the image plane (the outline), faded out toward the reach.
    const double u = t >= b ? t : t <= -b ? 0 : (t + b) * (t + b) / (4 * b);
    const double in_plane = std::sqrt(std::max(0.0, 1 - std::pow(n.dot(toward), 2)));
    const Eigen::Vector2d px = field.camera().Project(p);
    const double e = field.Middle(px) - field.camera().Depth(p);
    const double w = SmoothStep((in_plane - options.grazing_from) / (1 - options.grazing_from)) *
                     SmoothStep(1 - std::abs(e) / options.rim_mm);
    const double fade = t < 0 ? 1 - SmoothStep(2 * (-t / options.reach_mm) - 1) : 1.0;
    double d = ((1 - w) * u + w * t * fade) * field.Seam(px);
    if (!held.empty() && options.pin_blend_mm > 0) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const int h : held)
        if (h >= 0 && h < V.rows()) nearest = std::min(nearest, (V.row(h) - V.row(v)).norm());
      d *= SmoothStep(nearest / options.pin_blend_mm);
    }
    if (d == 0) continue;
    D.row(v) = d * n.transpose();
    ++sum.moved;
    sum.max_out_mm = std::max(sum.max_out_mm, d);
    sum.max_in_mm = std::max(sum.max_in_mm, -d);
  }
  *displacement = std::move(D);
  if (summary) *summary = sum;
  return Status::Ok();
}

}  // namespace headclone
