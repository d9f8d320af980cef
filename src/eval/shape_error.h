#pragma once
// How far one head of the generic topology is from another (a clone from its known subject):
// per-vertex distances over the skin and hair after the scale and translation that align them
// best (paper 2.3's global transform), in the second head's units.

#include "core/generic_head.h"

namespace headclone {

struct ShapeError {
  double median = 0, p90 = 0, max = 0;
};

/// `a` and `b` are #V by 3 vertex positions of meshes with head.mesh's topology.
ShapeError MeasureShapeError(const GenericHead& head, const Eigen::MatrixXd& a,
                             const Eigen::MatrixXd& b);

}  // namespace headclone
