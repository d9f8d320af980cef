#include "editor/depth_window.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace headclone {

DepthWindow::DepthWindow(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Camera& camera,
                         const Eigen::Vector2d& origin, double cell, int nx, int ny)
    : origin_(origin), cell_(cell), w_(nx), h_(ny) {
  near_.assign(static_cast<size_t>(w_) * h_, std::numeric_limits<double>::infinity());
  far_.assign(static_cast<size_t>(w_) * h_, -std::numeric_limits<double>::infinity());
  std::vector<Eigen::Vector3d> q(V.rows());  // cell x, y and depth
  for (int v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose();
    const Eigen::Vector2d px = (camera.Project(p) - origin_) / cell_;
    q[v] = {px.x(), px.y(), camera.Depth(p)};
  }
  for (int f = 0; f < F.rows(); ++f) Raster(q[F(f, 0)], q[F(f, 1)], q[F(f, 2)]);
}

double DepthWindow::Around(const Eigen::Vector2d& px) const {
  const Eigen::Vector2d g = (px - origin_) / cell_;
  const int x = static_cast<int>(std::floor(g.x() - 0.5)),
            y = static_cast<int>(std::floor(g.y() - 0.5));
  double d = -std::numeric_limits<double>::infinity();
  for (int dy = 0; dy <= 1; ++dy)
    for (int dx = 0; dx <= 1; ++dx) d = std::max(d, Near(x + dx, y + dy));
  return d;
}

double DepthWindow::Near(int x, int y) const {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return std::numeric_limits<double>::infinity();
  return near_[static_cast<size_t>(y) * w_ + x];
}

double DepthWindow::Far(int x, int y) const {
  if (x < 0 || y < 0 || x >= w_ || y >= h_) return -std::numeric_limits<double>::infinity();
  return far_[static_cast<size_t>(y) * w_ + x];
}

void DepthWindow::Raster(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c) {
  const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
  if (area == 0) return;
  const int xa = std::max(0, static_cast<int>(std::ceil(std::min({a.x(), b.x(), c.x()}) - 0.5))),
            xb = std::min(w_ - 1,
                          static_cast<int>(std::floor(std::max({a.x(), b.x(), c.x()}) - 0.5))),
            ya = std::max(0, static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()}) - 0.5))),
            yb = std::min(h_ - 1,
                          static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()}) - 0.5)));
  for (int y = ya; y <= yb; ++y) {
    for (int x = xa; x <= xb; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      const double wa = ((b.x() - px) * (c.y() - py) - (c.x() - px) * (b.y() - py)) / area,
                   wb = ((c.x() - px) * (a.y() - py) - (a.x() - px) * (c.y() - py)) / area,
                   wc = 1 - wa - wb;
      if (wa < 0 || wb < 0 || wc < 0) continue;
      const double z = wa * a.z() + wb * b.z() + wc * c.z();
      const size_t i = static_cast<size_t>(y) * w_ + x;
      near_[i] = std::min(near_[i], z);
      far_[i] = std::max(far_[i], z);
    }
  }
}

}  // namespace headclone
