#pragma once
// The generic head's procedural textures, written beside the mesh (generic_head_eye.png,
// generic_head_teeth.png).

#include "core/image.h"

namespace headclone::head_builder {

/// 256 x 256 eye texture in the eyeball's azimuthal UV map (parts.h, AddSphere): pupil, a
/// streaked iris with a limbal ring, and the sclera reddening toward the back.
Image MakeEyeTexture();

/// 512 x 128 teeth texture: the upper half has the tooth boundaries (premolars, canine, lateral
/// and central incisors, mirrored), the lower half is plain and darker (the inner faces).
Image MakeTeethTexture();

}  // namespace headclone::head_builder
