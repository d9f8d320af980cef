#include "editor/membrane.h"

#include <Eigen/SparseCholesky>

namespace headclone {

bool SolveMembrane(int nx, int ny, std::vector<int>* index, std::vector<double>* value) {
  std::vector<int> unknown;
  for (int c = 0; c < nx * ny; ++c)
    if ((*index)[c] == 0) (*index)[c] = static_cast<int>(unknown.size()), unknown.push_back(c);
  if (unknown.empty()) return true;
  const int m = static_cast<int>(unknown.size());
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
  for (int i = 0; i < m; ++i) {
    const int c = unknown[i], x = c % nx, y = c / nx;
    t.emplace_back(i, i, 4.0);
    const int nb[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
    for (const auto& q : nb) {
      if (q[0] < 0 || q[1] < 0 || q[0] >= nx || q[1] >= ny) continue;
      const int d = q[1] * nx + q[0];
      if ((*index)[d] >= 0)
        t.emplace_back(i, (*index)[d], -1.0);
      else
        rhs[i] += (*value)[d];  // fixed, or outside (0)
    }
  }
  Eigen::SparseMatrix<double> A(m, m);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::VectorXd u = solver.solve(rhs);
  for (int i = 0; i < m; ++i) (*value)[unknown[i]] = u[i];
  return true;
}

}  // namespace headclone
