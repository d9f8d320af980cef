#pragma once
// How open each eye is in the front photo. dlib's six points per eye follow an open eye's lids
// well but, on a closed eye, still draw an almond a fifth of the eye's width high above the
// lash line, so a clone of a sleeping or blinking face would stare. The eye itself tells: an
// open eye shows sclera, iris and pupil between the lids, colours far from the lid skin; a
// closed one only its lash line. Measured column by column across the eye's middle, against
// the skin just below the lower lid.

#include <Eigen/Core>
#include <array>

#include "core/image.h"

namespace headclone {

struct EyeAperture {
  /// The median height (pixels) of the eye between the lids over the middle of the eye: sclera,
  /// iris and pupil, or a closed eye's lash line.
  double opening_px = 0;
  double width_px = 0;  ///< corner to corner
  /// The opening is under kClosedEyeOpening of the width: the lids meet.
  bool closed = false;
  /// Closed: the row where the lids meet at the outer lid point, the middle and the inner lid
  /// point (dlib's order along the upper lid: 1, between 1 and 2, 2).
  std::array<double, 3> lid_line_y{};
  /// Open: the iris's colour (RGB, 0..1), the median of the eye pixels in the middle of the eye
  /// between their 15th and 55th percentile of luminance (brighter than pupil and lashes, darker
  /// than the sclera and highlights). iris_seen is false for a closed eye or under 20 such pixels.
  bool iris_seen = false;
  Eigen::Vector3d iris_rgb = Eigen::Vector3d::Zero();
};

/// The opening (a fraction of the eye's width) under which an eye counts as closed: an open
/// eye's visible height is a third of its width, narrowed still a sixth; a closed eye's lash line
/// is a twentieth.
inline constexpr double kClosedEyeOpening = 0.1;

/// `eye`: dlib's six points of one eye in `front`'s pixels (corner, two upper lid points, the
/// other corner, two lower lid points). Measures nothing (opening 0, not closed) when the eye or
/// the skin below it is off the photo.
EyeAperture MeasureEyeAperture(const Image& front, const std::array<Eigen::Vector2d, 6>& eye);

}  // namespace headclone
