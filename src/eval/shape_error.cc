#include "eval/shape_error.h"

#include <algorithm>

#include "points/feature_points_3d.h"

namespace headclone {

ShapeError MeasureShapeError(const GenericHead& head, const Eigen::MatrixXd& a,
                             const Eigen::MatrixXd& b) {
  const std::vector<int> surface = PartVertices(head.mesh, {"skin", "hair"});
  Eigen::MatrixXd A(surface.size(), 3), B(surface.size(), 3);
  for (size_t k = 0; k < surface.size(); ++k) {
    A.row(k) = a.row(surface[k]);
    B.row(k) = b.row(surface[k]);
  }
  const Eigen::MatrixXd aligned = FitScaleTranslation(A, B).Apply(A);
  std::vector<double> d(A.rows());
  for (int i = 0; i < A.rows(); ++i) d[i] = (aligned.row(i) - B.row(i)).norm();
  std::sort(d.begin(), d.end());
  ShapeError e;
  if (d.empty()) return e;
  e.median = d[d.size() / 2];
  e.p90 = d[d.size() * 9 / 10];
  e.max = d.back();
  return e;
}

}  // namespace headclone
