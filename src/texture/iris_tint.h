#pragma once
// The clone's eyes in the photo's iris colour. The eyeballs are the generic head's, and their
// texture (generic_models/generic_head_eye.png, a centred disc: black pupil, iris ring, white
// sclera, pink rim) had given every clone the same blue-grey iris.

#include <Eigen/Core>

#include "core/image.h"

namespace headclone {

/// Tints the iris of an eye texture laid out as the generic head's: its iris texels, those of
/// middle luminance (between the pupil's black and the brightness of the sclera and the rim),
/// are scaled per channel so that their mean becomes `rgb` (0..1), which keeps the iris's
/// streaks. Returns how many texels it tinted (0 leaves the texture as it was).
int TintIris(const Eigen::Vector3d& rgb, Image* eye_texture);

}  // namespace headclone
