#pragma once
// make_generic_head's small numeric helpers: angles, smooth falloffs and the monotone profile
// curves the head's cross-sections are lofted from.

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace headclone::head_builder {

constexpr double kPi = 3.14159265358979323846;
inline double Deg(double d) { return d * kPi / 180.0; }
inline double Smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}
inline double Bump(double u) {  // compact C1 bump on [-1, 1]
  const double a = 1 - u * u;
  return a > 0 ? a * a : 0.0;
}
inline double Gauss2(double x, double y, double cx, double cy, double sx, double sy) {
  const double dx = (x - cx) / sx, dy = (y - cy) / sy;
  return std::exp(-0.5 * (dx * dx + dy * dy));
}
inline double DistanceToSegment(double x, double y, double ax, double ay, double bx, double by) {
  const double vx = bx - ax, vy = by - ay;
  const double t = std::clamp(((x - ax) * vx + (y - ay) * vy) / (vx * vx + vy * vy), 0.0, 1.0);
  return std::hypot(x - ax - t * vx, y - ay - t * vy);
}

// Monotone piecewise-cubic (PCHIP) interpolation through (y, v) keys; clamped outside.
class Profile {
 public:
  Profile(std::vector<double> y, std::vector<double> v) : y_(std::move(y)), v_(std::move(v)) {
    const size_t n = y_.size();
    std::vector<double> h(n - 1), d(n - 1);
    for (size_t i = 0; i + 1 < n; ++i) {
      h[i] = y_[i + 1] - y_[i];
      d[i] = (v_[i + 1] - v_[i]) / h[i];
    }
    m_.assign(n, 0.0);
    m_[0] = d[0];
    m_[n - 1] = d[n - 2];
    for (size_t i = 1; i + 1 < n; ++i) {
      if (d[i - 1] * d[i] <= 0) continue;
      const double w1 = 2 * h[i] + h[i - 1], w2 = h[i] + 2 * h[i - 1];
      m_[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i]);
    }
  }
  double operator()(double y) const {
    if (y <= y_.front()) return v_.front();
    if (y >= y_.back()) return v_.back();
    const size_t i = std::upper_bound(y_.begin(), y_.end(), y) - y_.begin() - 1;
    const double h = y_[i + 1] - y_[i], t = (y - y_[i]) / h;
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * v_[i] + (t3 - 2 * t2 + t) * h * m_[i] +
           (-2 * t3 + 3 * t2) * v_[i + 1] + (t3 - t2) * h * m_[i + 1];
  }

 private:
  std::vector<double> y_, v_, m_;
};

}  // namespace headclone::head_builder
