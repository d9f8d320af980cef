#pragma once
// The generic head's animation structure (animation.json): the Minimum Perceptible Actions of the
// pseudo-muscle structure (Kalra et al. 1991), the MPEG-4 FAP -> MPA mapping and the neutral FAPU
// distances. The MPAs and the FAPU are measured on the feature points, so head->points and
// head->mesh must be set first.

#include "assembly.h"
#include "core/generic_head.h"

namespace headclone::head_builder {

/// The neutral FAPU distances (ES0, IRISD0, ENS0, MNS0, MW0) from the feature points.
void BuildFapu(GenericHead* head);

/// The MPAs, appended to head->mpas: displacement fields for the lips, cheeks, brows and nose
/// (mpas.cc), then rotations of the jaw, the lids and the eyeballs.
void BuildMpas(const Assembly& a, GenericHead* head);

/// The FAP -> MPA mappings, appended to head->fap_mappings.
void BuildFapMappings(GenericHead* head);

}  // namespace headclone::head_builder
