#pragma once
// Local relief on the base surface of the generic head: the face's features and the ears, as
// displacements (mm) along the section normal.

#include <Eigen/Core>
#include <cmath>

#include "head_math.h"

namespace headclone::head_builder {

/// Relief of the face in front view coordinates (x, y): nose (ridge, tip, alae, nostrils), brow
/// ridge, eye sockets, cheekbones and cheeks, lips, philtrum, nasolabial folds, mandible, chin
/// boss and the Adam's apple.
double FaceRelief(double x, double y);

/// The left ear's frame on the side of the head, in side coordinates (z, y); mirrored for the
/// right one.
struct EarFrame {
  double zc = -14, yc = 2;    // centre
  double az = 17, ay = 31.5;  // half-width and half-height
  double tilt = Deg(12);      // top leaning back
  // Local coordinates: p toward the face (+z), q up.
  Eigen::Vector2d Local(double z, double y) const {
    const double dz = z - zc, dy = y - yc;
    return {dz * std::cos(tilt) - dy * std::sin(tilt), dz * std::sin(tilt) + dy * std::cos(tilt)};
  }
  Eigen::Vector2d Global(double p, double q) const {
    return {zc + p * std::cos(tilt) + q * std::sin(tilt),
            yc - p * std::sin(tilt) + q * std::cos(tilt)};
  }
  Eigen::Vector2d AtAngle(double degrees, double rho) const {  // ear-local polar position
    return Global(rho * az * std::cos(Deg(degrees)), rho * ay * std::sin(Deg(degrees)));
  }
};
inline const EarFrame kEar;

/// The ear as relief in side coordinates (z, y): helix rim, the ear's body, antihelix, concha,
/// lobe and tragus. Returns the outward displacement (mm).
double EarRelief(double z, double y);

}  // namespace headclone::head_builder
