#pragma once
// The generic head's named feature points (feature_points.json): each bound to a skin vertex (the
// pupils to their eyeball's front pole), with its group, the views that see it, the coordinates
// each view gives, its MPEG-4 FDP and its mirror partner.

#include <vector>

#include "assembly.h"
#include "core/generic_head.h"

namespace headclone::head_builder {

/// Every feature point, in the file's order: outline and hair, brows, eyes, nose, mouth, chin and
/// cheeks, ears, profile, neck, back of the head, side hairline.
std::vector<FeaturePoint> BuildFeaturePoints(const Assembly& a);

}  // namespace headclone::head_builder
