#include "parts.h"

#include <cmath>

#include "head_math.h"

namespace headclone::head_builder {

void AddSphere(const Eigen::Vector3d& center, double radius, const std::vector<double>& polar_deg,
               int segments, std::vector<Eigen::Vector3d>* V, std::vector<Eigen::Vector2d>* UV,
               std::vector<Eigen::Vector3i>* F) {
  const int base = static_cast<int>(V->size());
  auto uv_of = [](double polar, double az) {
    const double rho = 0.5 * std::sqrt(polar / kPi);
    return Eigen::Vector2d(0.5 + rho * std::cos(az), 0.5 + rho * std::sin(az));
  };
  V->push_back(center + Eigen::Vector3d(0, 0, radius));
  UV->push_back({0.5, 0.5});
  const int rings = static_cast<int>(polar_deg.size());
  for (int r = 0; r < rings; ++r) {
    const double a = Deg(polar_deg[r]);
    for (int k = 0; k < segments; ++k) {
      const double az = 2 * kPi * k / segments;
      V->push_back(center + radius * Eigen::Vector3d(std::sin(a) * std::cos(az),
                                                     std::sin(a) * std::sin(az), std::cos(a)));
      UV->push_back(uv_of(a, az));
    }
  }
  V->push_back(center + Eigen::Vector3d(0, 0, -radius));
  UV->push_back({0.98, 0.5});
  const int back = static_cast<int>(V->size()) - 1;
  auto ring = [&](int r, int k) { return base + 1 + r * segments + (k % segments); };
  for (int k = 0; k < segments; ++k) F->emplace_back(base, ring(0, k), ring(0, k + 1));
  for (int r = 0; r + 1 < rings; ++r) {
    for (int k = 0; k < segments; ++k) {
      F->emplace_back(ring(r, k), ring(r + 1, k), ring(r + 1, k + 1));
      F->emplace_back(ring(r, k), ring(r + 1, k + 1), ring(r, k + 1));
    }
  }
  for (int k = 0; k < segments; ++k)
    F->emplace_back(back, ring(rings - 1, k + 1), ring(rings - 1, k));
}

void AddTeethRow(double y_top, double y_bottom, double z_front, double depth, bool upper,
                 std::vector<Eigen::Vector3d>* V, std::vector<Eigen::Vector2d>* UV,
                 std::vector<Eigen::Vector3i>* F) {
  const int stations = 17;
  const double half_span = 25.0, bend = 0.028;
  const int base = static_cast<int>(V->size());
  // Arc length parameter so the texture's tooth boundaries sit where the teeth are.
  std::vector<double> s_len(stations, 0.0);
  auto arch = [&](double x) { return Eigen::Vector2d(x, z_front - bend * x * x); };
  for (int i = 1; i < stations; ++i) {
    const double x0 = -half_span + 2 * half_span * (i - 1) / (stations - 1);
    const double x1 = -half_span + 2 * half_span * i / (stations - 1);
    s_len[i] = s_len[i - 1] + (arch(x1) - arch(x0)).norm();
  }
  for (int i = 0; i < stations; ++i) {
    const double x = -half_span + 2 * half_span * i / (stations - 1);
    const Eigen::Vector2d c = arch(x);
    Eigen::Vector2d n(2 * bend * x, 1.0);  // outward normal of z = z_front - bend x^2
    n.normalize();
    const Eigen::Vector2d in = c - depth * n;
    const double u = s_len[i] / s_len.back();
    // Order: outer top, outer bottom, inner bottom, inner top.
    V->push_back({c.x(), y_top, c.y()});
    V->push_back({c.x(), y_bottom, c.y()});
    V->push_back({in.x(), y_bottom, in.y()});
    V->push_back({in.x(), y_top, in.y()});
    // Outer face in the upper half of the texture (where the tooth boundaries are), inner faces
    // in the plain lower half.
    UV->push_back({u, upper ? 1.0 : 0.5});
    UV->push_back({u, upper ? 0.5 : 1.0});
    UV->push_back({u, 0.02});
    UV->push_back({u, 0.3});
  }
  auto id = [&](int i, int k) { return base + 4 * i + k; };
  for (int i = 0; i + 1 < stations; ++i) {
    for (int k = 0; k < 4; ++k) {
      const int k1 = (k + 1) % 4;
      // Quad (i,k) (i,k1) (i+1,k1) (i+1,k) wound so that normals face out of the tube.
      F->emplace_back(id(i, k), id(i + 1, k1), id(i + 1, k));
      F->emplace_back(id(i, k), id(i, k1), id(i + 1, k1));
    }
  }
  F->emplace_back(id(0, 0), id(0, 2), id(0, 1));
  F->emplace_back(id(0, 0), id(0, 3), id(0, 2));
  const int e = stations - 1;
  F->emplace_back(id(e, 0), id(e, 1), id(e, 2));
  F->emplace_back(id(e, 0), id(e, 2), id(e, 3));
}

}  // namespace headclone::head_builder
