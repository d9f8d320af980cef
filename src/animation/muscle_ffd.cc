#include "animation/muscle_ffd.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace headclone {

namespace {

constexpr int kN = MuscleLattice::kDegree;
constexpr int kControlPoints = MuscleLattice::kControlPoints;

double Bernstein(int i, double t) {
  static const double kBinom[] = {1, 3, 3, 1};
  return kBinom[i] * std::pow(1 - t, kN - i) * std::pow(t, i);
}

// Tensor-product Bernstein basis at local coordinates stu, control point (i, j, k) at
// (i * (n+1) + j) * (n+1) + k.
Eigen::Matrix<double, 1, kControlPoints> Basis(const Eigen::Vector3d& stu) {
  double bx[kN + 1], by[kN + 1], bz[kN + 1];  // the 1D factors, 3 (n+1) instead of 3 (n+1)^3
  for (int i = 0; i <= kN; ++i)
    bx[i] = Bernstein(i, stu.x()), by[i] = Bernstein(i, stu.y()), bz[i] = Bernstein(i, stu.z());
  Eigen::Matrix<double, 1, kControlPoints> b;
  for (int i = 0; i <= kN; ++i)
    for (int j = 0; j <= kN; ++j)
      for (int k = 0; k <= kN; ++k) b[(i * (kN + 1) + j) * (kN + 1) + k] = bx[i] * by[j] * bz[k];
  return b;
}

Eigen::Vector3d Local(const MuscleLattice& l, const Eigen::Vector3d& X) {
  return (X - l.origin).cwiseQuotient(l.size);
}

Eigen::Vector3d ControlPoint(const MuscleLattice& l, int index) {
  const int i = index / ((kN + 1) * (kN + 1)), j = (index / (kN + 1)) % (kN + 1),
            k = index % (kN + 1);
  return l.origin + Eigen::Vector3d(i, j, k).cwiseProduct(l.size) / kN;
}

}  // namespace

Eigen::Matrix<double, 1, MuscleLattice::kControlPoints> MuscleBasis(const MuscleLattice& l,
                                                                    const Eigen::Vector3d& X) {
  return Basis(Local(l, X));
}

Eigen::Vector3d MuscleFfd(const MuscleLattice& l, const Eigen::Vector3d& X, double I) {
  const auto b = Basis(Local(l, X));
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int q = 0; q < kControlPoints; ++q)
    out += b[q] * (ControlPoint(l, q) + I * l.dP.row(q).transpose());
  return out;
}

MuscleLattice RegionLattice(const Eigen::MatrixXd& V, const std::vector<int>& region) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int v : region) {
    lo = lo.cwiseMin(V.row(v).transpose());
    hi = hi.cwiseMax(V.row(v).transpose());
  }
  const Eigen::Vector3d pad = (0.05 * (hi - lo)).cwiseMax(1.0);
  MuscleLattice l;
  l.origin = lo - pad;
  l.size = hi - lo + 2 * pad;
  l.dP = Eigen::MatrixXd::Zero(kControlPoints, 3);
  return l;
}

Eigen::MatrixXd FitControlPoints(const MuscleLattice& l, const Eigen::MatrixXd& V,
                                 const std::vector<int>& region,
                                 const std::vector<Eigen::Vector3d>& D) {
  Eigen::MatrixXd B(region.size(), kControlPoints), R(region.size(), 3);
  for (size_t r = 0; r < region.size(); ++r) {
    B.row(r) = Basis(Local(l, V.row(region[r]).transpose()));
    R.row(r) = D[r].transpose();
  }
  Eigen::MatrixXd A = B.transpose() * B;
  const double lambda = 1e-6 * A.trace() / kControlPoints;
  A.diagonal().array() += lambda;
  return A.ldlt().solve(B.transpose() * R);
}

}  // namespace headclone
