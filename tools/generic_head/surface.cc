#include "surface.h"

#include <algorithm>
#include <cmath>

#include "anthropometry.h"
#include "head_math.h"
#include "relief.h"

namespace headclone::head_builder {
namespace {

// Midline profiles of the base surface (without nose, lips and chin relief).
const Profile kFrontZ({-175, -130, -112, -105, -100, -95, -85, -72, -62, -51, -40, -29, -20, -5, 10,
                       24, 38, 48, 60},
                      {44, 39, 40, 48, 64, 80, 90, 88, 93, 94.5, 97, 99.5, 97, 93, 89, 91, 97, 95,
                       88});
const Profile kBackZ({-175, -100, -70, -45, -20, 10, 40, 60},
                     {-62, -52, -54, -62, -78, -90, -95, -90});
const Profile kCenterZ({-175, -120, -80, -40, 0, 40, 60}, {-8, -5, 0, 5, 0, -5, 0});
const Profile kHalfWidth({-175, -150, -115, -100, -88, -70, -45, -20, 5, 20, 45, 60},
                         {66, 56, 52, 49, 48, 52, 60, 66, 70, 74, 76, 72});
const Profile kExponent({-175, -120, -90, -60, -20, 10, 40, 60},
                        {2.1, 2.1, 1.95, 1.95, 2.1, 2.25, 2.15, 2.1});

}  // namespace

Eigen::Vector2d Section(double y, double theta) {
  double s = 1.0;
  double yy = y;
  if (y > kCapY) {  // ellipsoidal skull cap
    const double u = (y - kCapY) / (kVertexY - kCapY);
    s = std::sqrt(std::max(0.0, 1 - u * u));
    yy = kCapY;
  }
  const double c = kCenterZ(yy);
  const double w = kHalfWidth(yy) * s;
  const double d = (std::cos(theta) >= 0 ? kFrontZ(yy) - c : c - kBackZ(yy)) * s;
  const double n = kExponent(yy);
  const double st = std::abs(std::sin(theta)), ct = std::abs(std::cos(theta));
  const double r =
      1.0 /
      std::pow(std::pow(st / std::max(w, 1e-9), n) + std::pow(ct / std::max(d, 1e-9), n), 1.0 / n);
  return {r * std::sin(theta), c + r * std::cos(theta)};
}

Eigen::Vector2d SectionNormal(double y, double theta) {
  const double e = 1e-4;
  const Eigen::Vector2d t = Section(y, theta + e) - Section(y, theta - e);
  Eigen::Vector2d n(t.y(), -t.x());
  if (n.norm() < 1e-12) return {std::sin(theta), std::cos(theta)};
  n.normalize();
  if (n.dot(Eigen::Vector2d(std::sin(theta), std::cos(theta))) < 0) n = -n;
  return n;
}

Eigen::Vector3d SurfacePoint(double y, double theta) {
  const Eigen::Vector2d p = Section(y, theta);
  const Eigen::Vector2d n = SectionNormal(y, theta);
  double d = 0;
  const double front = Smoothstep(0.15, 0.45, std::cos(theta));
  if (front > 0) d += front * FaceRelief(p.x(), y);
  const double side = std::abs(std::sin(theta));
  if (side > 0.5 && std::cos(theta) < 0.35) d += EarRelief(p.y(), y);
  return {p.x() + d * n.x(), y, p.y() + d * n.y()};
}

Eigen::Vector3d VertexPole() { return {0, kVertexY, kCenterZ(kCapY)}; }

double HairlineY(double theta_deg) {
  static const Profile h({0, 20, 35, 50, 62, 72, 80, 88, 97, 108, 120, 140, 180},
                         {84, 81, 74, 66, 55, 35, 12, 25, 37, 28, 10, -20, -42});
  return h(std::abs(theta_deg));
}

}  // namespace headclone::head_builder
