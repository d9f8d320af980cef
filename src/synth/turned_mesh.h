#pragma once
// A subject's mesh turned about an axis through the origin, for photographing it pitched, rolled
// or turned (the photo path's tests and benchmarks).

#include <Eigen/Core>

#include "core/mesh.h"

namespace headclone {

/// `mesh` with its vertices turned by `degrees` about `axis` (a unit vector) through the origin
/// (right-handed); the rest of the mesh unchanged.
Mesh Turned(const Mesh& mesh, const Eigen::Vector3d& axis, double degrees);

}  // namespace headclone
