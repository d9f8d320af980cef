#include "deform/restore_parts.h"

namespace headclone {

PlacedPart RestorePartShape(const Eigen::MatrixXd& original, const std::vector<int>& vertices,
                            Eigen::MatrixXd* deformed) {
  PlacedPart placed;
  if (vertices.empty()) return placed;
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero(), c1 = Eigen::Vector3d::Zero();
  for (int v : vertices) {
    c0 += original.row(v).transpose();
    c1 += deformed->row(v).transpose();
  }
  c0 /= vertices.size();
  c1 /= vertices.size();
  double num = 0, den = 0;
  for (int v : vertices) {
    const Eigen::Vector3d a = original.row(v).transpose() - c0,
                          b = deformed->row(v).transpose() - c1;
    num += a.dot(b);
    den += a.squaredNorm();
  }
  placed.scale = den > 0 ? num / den : 1.0;
  placed.translation = c1 - placed.scale * c0;
  for (int v : vertices)
    deformed->row(v) =
        (placed.scale * original.row(v).transpose() + placed.translation).transpose();
  return placed;
}

}  // namespace headclone
