#pragma once
// The generic head's front and side wireframes (wireframes.json): ordered contours of feature
// point names that the snakes start from.

#include "core/generic_head.h"

namespace headclone::head_builder {

/// Fills head->front and head->side. Open front contours run from the subject's right (image
/// left) to the left; the side view's contours use the subject's left ("_l") points.
void BuildWireframes(GenericHead* head);

}  // namespace headclone::head_builder
