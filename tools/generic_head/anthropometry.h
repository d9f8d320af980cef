#pragma once
// The generic head's anthropometric constants (mm; origin between the ears at tragion height,
// y up, +z out of the face, +x the subject's left). Midline heights after Farkas (1994) adult
// means; docs/generic_head.md cites the sources.

namespace headclone::head_builder {

constexpr double kVertexY = 134;   // top of the head (vertex)
constexpr double kCapY = 42;       // where the skull cap starts
constexpr double kEyeY = 10;       // eye fissure line (endocanthion/exocanthion height)
constexpr double kStomionY = -51;  // mouth line
constexpr double kNeckBottomY = -175;
constexpr double kEyeCenterX = 31.5;  // pupil: interpupillary distance 63
constexpr double kEyeInnerX = 18.0;   // endocanthion: intercanthal width 36
constexpr double kEyeOuterX = 45.0;   // exocanthion: biocular width 90
constexpr double kEyeballRadius = 12.5;
constexpr double kCorneaZ = 81.0;
constexpr double kEyeballZ = kCorneaZ - kEyeballRadius;
constexpr double kLidRadius = 17.0;  // lid surface sphere: flatter than the eyeball
constexpr double kLidCenterZ = kCorneaZ + 1.3 - kLidRadius;
constexpr double kMouthCornerX = 26.5;  // cheilion: mouth width 53

}  // namespace headclone::head_builder
