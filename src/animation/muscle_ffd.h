#pragma once
// The pseudo-muscles' free-form deformation (Kalra et al. 1992; ALGORITHMS.md 6.1): a 4 x 4 x 4
// Bernstein lattice over a region, its basis at a point, its box fitted to a region and its
// control-point displacements fitted, by least squares, to a table of displacements.

#include <Eigen/Core>
#include <vector>

namespace headclone {

/// The FFD lattice of a pseudo-muscle (Kalra et al. 1992; ALGORITHMS.md 6.1): a box (origin,
/// size) over the muscle's region with (degree+1)^3 Bernstein control points
/// P_ijk = origin + (i, j, k) / degree * size. At intensity I the control points move by I * dP and
/// a region point X goes to X' = sum P'_ijk B_ijk(s,t,u). The generic table's muscles act by
/// displacing control points only: the RFFD weights stay 1, where the rational FFD is this FFD.
struct MuscleLattice {
  static constexpr int kDegree = 3;  ///< 4 x 4 x 4 control points
  static constexpr int kControlPoints = (kDegree + 1) * (kDegree + 1) * (kDegree + 1);
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), size = Eigen::Vector3d::Ones();
  Eigen::MatrixXd dP;  ///< 64 by 3 control-point displacements at intensity 1 (mm)
};
/// The lattice's image of X at intensity I (direct evaluation of the formula above).
Eigen::Vector3d MuscleFfd(const MuscleLattice& lattice, const Eigen::Vector3d& X, double I);

/// The tensor-product Bernstein basis B_ijk at X's local coordinates in the lattice, control
/// point (i, j, k) at (i * (n+1) + j) * (n+1) + k: X' - X = I * basis * dP.
Eigen::Matrix<double, 1, MuscleLattice::kControlPoints> MuscleBasis(const MuscleLattice& lattice,
                                                                    const Eigen::Vector3d& X);

/// The lattice over the region's box on a mesh (rows of `V`), padded by 5 % (at least 1 mm) so
/// that no vertex sits on a face; dP zero.
MuscleLattice RegionLattice(const Eigen::MatrixXd& V, const std::vector<int>& region);

/// Control-point displacements whose FFD reproduces `D` (one per region vertex) on the region
/// (ridge least squares: the control points a region does not reach stay put).
Eigen::MatrixXd FitControlPoints(const MuscleLattice& lattice, const Eigen::MatrixXd& V,
                                 const std::vector<int>& region,
                                 const std::vector<Eigen::Vector3d>& D);

}  // namespace headclone
