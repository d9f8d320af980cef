#pragma once
// Range scans with known answers: the surface a scanner sees of a head (a synthetic subject, say),
// in other units and axes, optionally cut to what a frontal range camera sees.

#include <Eigen/Core>

#include "core/mesh.h"

namespace headclone {

/// The surface a scanner sees of `head`: skin, hair and eyes (no teeth), one part, vertex
/// coloured from the head's materials (no texture), in scan units (`scale` per mm), moved by
/// p -> R p + t. `front_only` keeps the faces turned toward +z (before the move): a frontal range
/// camera's view, with an open boundary and no back of the head.
Mesh SyntheticScan(const Mesh& head, double scale, const Eigen::Matrix3d& R,
                   const Eigen::Vector3d& t, bool front_only);

}  // namespace headclone
