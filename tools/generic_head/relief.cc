#include "relief.h"

#include <algorithm>
#include <cmath>

#include "anthropometry.h"

namespace headclone::head_builder {
namespace {

// Nose profile: protrusion over the base surface at the midline, and half-width.
const Profile kNoseProtrusion({-31, -29.5, -27.5, -26, -23, -20, -17, -10, 2, 14, 24, 26},
                              {0, 0, 9, 16, 22, 23.5, 21.5, 16, 9.5, 4, 0.5, 0});
const Profile kNoseHalfWidth({-31, -29.5, -26, -22, -18, -12, 0, 14, 26},
                             {14, 16, 17, 15, 12.5, 10.5, 9, 8, 7});

}  // namespace

double FaceRelief(double x, double y) {
  const double ax = std::abs(x);
  double d = 0;
  // Nose: ridge, tip, alae and nostril hollows.
  const double hw = kNoseHalfWidth(y);
  double nose = kNoseProtrusion(y) * Bump(x / hw);
  nose += 5.0 * Gauss2(ax, y, 14.0, -25.0, 3.5, 3.0);  // alae
  nose -= 7.0 * Gauss2(ax, y, 6.5, -28.6, 2.6, 1.2);   // nostrils (from below)
  d += std::max(nose, 0.0);
  // Brow ridge, stronger above the eyes.
  const double brow_y = 32.0 + 3.0 * std::exp(-std::pow((ax - 30) / 14.0, 2)) - 0.002 * ax * ax;
  d += 2.8 * Bump((y - brow_y) / 9.0) * (0.5 + 0.5 * std::exp(-std::pow((ax - 28) / 16.0, 2))) *
       Smoothstep(62, 45, ax);
  // Eye sockets and the hollow under the eyes.
  d -= 6.0 * Gauss2(ax, y, kEyeCenterX, 11.0, 11.0, 10.0);
  d -= 1.5 * Gauss2(ax, y, 30.0, -6.0, 10.0, 4.0);
  // Cheekbones and cheeks.
  d += 4.0 * Gauss2(ax, y, 46.0, -2.0, 9.0, 8.0);
  d += 3.0 * Gauss2(ax, y, 38.0, -30.0, 14.0, 14.0);
  // Lips: upper and lower vermilion, the rolled-in mouth line, corner dimples.
  d += 6.5 * Bump((y + 45.5) / 7.0) * Bump(x / 28.0);
  d += 6.0 * Bump((y + 57.5) / 7.5) * Bump(x / 26.0);
  d -= 2.0 * Bump((y - kStomionY) / 2.5) * Bump(x / 28.0);
  d -= 3.0 * Gauss2(ax, y, kMouthCornerX, kStomionY, 3.0, 3.0);
  // Philtrum: a groove between two ridges on the upper lip.
  const double philtrum = Bump((y + 34.5) / 5.0);
  d += philtrum * (-0.8 * std::exp(-0.5 * std::pow(x / 1.8, 2)) +
                   0.6 * std::exp(-0.5 * std::pow((ax - 4.5) / 1.5, 2)));
  // Nasolabial folds from the alae toward the mouth corners.
  d -= 2.2 * std::exp(-0.5 * std::pow(DistanceToSegment(ax, y, 18.5, -27, 30, -57) / 2.5, 2)) *
       Smoothstep(-62, -55, y);
  // Mandible: below the jaw line (rising from the chin toward the gonion) the surface recedes.
  const double jaw_y = -99.0 + 0.0095 * ax * ax;
  d -= 9.0 * Smoothstep(jaw_y + 1.0, jaw_y - 9.0, y) * Smoothstep(8.0, 24.0, ax) *
       Smoothstep(jaw_y - 34.0, jaw_y - 16.0, y);
  // Chin boss and the Adam's apple.
  d += 3.0 * Gauss2(x, y, 0, -85, 14, 7);
  d += 3.0 * Gauss2(x, y, 0, -128, 8, 8);
  return d;
}

double EarRelief(double z, double y) {
  const Eigen::Vector2d l = kEar.Local(z, y);
  const double p = l.x(), q = l.y();
  const double rho = std::hypot(p / kEar.az, q / kEar.ay);
  if (rho > 1.2) return 0.0;
  const double ang = std::atan2(q / kEar.ay, p / kEar.az) * 180 / kPi;  // 0 = front, 90 = top
  const double back = std::max(0.0, -p / kEar.az);
  // Helix: a rim from the front-top attachment over the top and down the back to the lobe.
  const double helix_span = Smoothstep(45, 75, ang) + Smoothstep(-70, -100, ang);
  double h =
      (2.5 + 4.0 * back) * std::exp(-std::pow((rho - 0.82) / 0.2, 2)) * std::min(1.0, helix_span);
  // The ear's body, falling off at the rim; more at the back, where the ear stands off the head.
  h += (3.0 + 7.0 * back) * Smoothstep(1.05, 0.75, rho);
  // Antihelix ridge inside the helix, concha bowl, lobe, tragus.
  h += 2.5 * std::exp(-std::pow((rho - 0.58) / 0.09, 2)) * Smoothstep(10, 60, ang) *
       Smoothstep(-80, -40, -std::abs(ang - 120) + 40);
  h -= 3.5 * Gauss2(p, q, 2.0, -3.0, 6.0, 8.0);
  h += 5.0 * Gauss2(p, q, -2.0, -24.0, 6.5, 5.5);
  h += 4.0 * Gauss2(p, q, 13.0, -2.0, 3.0, 5.0);
  return std::max(h, 0.0) * Smoothstep(1.2, 0.98, rho);
}

}  // namespace headclone::head_builder
