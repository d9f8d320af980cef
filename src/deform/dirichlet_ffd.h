#pragma once
// Dirichlet free-form deformation (Moccozet & Magnenat-Thalmann 1997; paper section 2.3.1;
// ALGORITHMS.md section 3): every point is a Sibson (natural-neighbour) combination of control
// points plus 27 points of an enclosing box, so moving the controls moves the points smoothly
// and a point that is a control moves exactly with it. Precompute once per control set (sparse
// #points by #controls+27 weights), then apply to any number of displacement sets.
// CGAL stays inside dirichlet_ffd.cc.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "core/status.h"

namespace headclone {

struct DirichletFfdOptions {
  /// The 27 box points sit on a box this fraction of the control+point bounding box larger on
  /// every side (they keep all points inside the convex hull).
  double box_margin = 0.3;
  /// Control points are jittered by this fraction of the bounding-box diagonal before the
  /// Delaunay triangulation (symmetric heads put many points exactly on x = 0 and on common
  /// planes, a degenerate configuration). Deterministic.
  double jitter = 1e-5;
  /// The paper's 27 box points are a 3x3x3 lattice whose centre lies inside the head; with zero
  /// displacement it holds nearby points back (ALGORITHMS.md 3.5). false leaves it out (26).
  bool box_centre = true;
  Status Check() const;
};

struct DirichletFfdSummary {
  int controls = 0;
  int box_points = 27;  ///< 27, or 26 without the box centre
  int points = 0;
  int bound_points = 0;        ///< points that are controls themselves (weight 1 on their control)
  double mean_neighbours = 0;  ///< natural neighbours per point
  double seconds = 0;
};

class DirichletFfd {
 public:
  /// Computes the Sibson coordinates of every row of `points` (#P by 3) with respect to
  /// `controls` (#C by 3) and the box points. `bound[i]` >= 0 says point i is control bound[i]
  /// (an empty vector: none are); such points get exactly that control's motion.
  static Status Precompute(const Eigen::MatrixXd& controls, const Eigen::MatrixXd& points,
                           const std::vector<int>& bound, const DirichletFfdOptions& options,
                           DirichletFfd* ffd, DirichletFfdSummary* summary = nullptr);

  /// Deformed points: p + sum_j w_j d_j. `control_displacements` is #C by 3; the box points stay
  /// put unless `box_displacements` (#box_points by 3) is given.
  Eigen::MatrixXd Apply(const Eigen::MatrixXd& control_displacements,
                        const Eigen::MatrixXd* box_displacements = nullptr) const;

  /// #P by (#C + #box) row-stochastic weights (controls first, then the box points).
  const Eigen::SparseMatrix<double, Eigen::RowMajor>& weights() const { return weights_; }
  /// #box by 3 box point positions (27 or 26).
  const Eigen::MatrixXd& box_points() const { return box_; }
  int num_controls() const { return num_controls_; }

 private:
  Eigen::SparseMatrix<double, Eigen::RowMajor> weights_;
  Eigen::MatrixXd points_, box_;
  int num_controls_ = 0;
};

}  // namespace headclone
