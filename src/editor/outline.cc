#include "editor/outline.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace headclone {

bool InsidePolygon(const std::vector<Eigen::Vector2d>& outline, const Eigen::Vector2d& px) {
  bool inside = false;
  const size_t n = outline.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d &a = outline[i], &b = outline[j];
    if ((a.y() > px.y()) != (b.y() > px.y()) &&
        px.x() < (b.x() - a.x()) * (px.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

double DistanceToOutline(const std::vector<Eigen::Vector2d>& outline, const Eigen::Vector2d& q) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0, j = outline.size() - 1; i < outline.size(); j = i++) {
    const Eigen::Vector2d d = outline[i] - outline[j];
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((q - outline[j]).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (outline[j] + t * d - q).squaredNorm());
  }
  return std::sqrt(best);
}

double PolygonArea(const std::vector<Eigen::Vector2d>& p) {
  double a = 0;
  for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
    a += p[j].x() * p[i].y() - p[i].x() * p[j].y();
  return std::abs(a) / 2;
}

}  // namespace headclone
