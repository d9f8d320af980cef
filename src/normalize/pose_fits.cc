// The head's pose between the photos, fitted with Ceres (which stays inside this file): the roll
// of the front photo from its level landmark pairs, and the side frame's scale, offset and pitch
// from the heights of the profile marks against the front landmarks.
#include <ceres/ceres.h>

#include <cmath>

#include "normalize/normalize_steps.h"

namespace headclone::normalize {
namespace {

// The residual of a landmark pair that is level on an upright face: the angle theta that levels
// them is the head's roll.
struct LevelPair {
  LevelPair(const Eigen::Vector2d& l, const Eigen::Vector2d& r) : d(l - r) {}
  template <typename T>
  bool operator()(const T* theta, T* residual) const {
    // y of the pair's difference after turning the photo by -theta.
    residual[0] = -sin(theta[0]) * T(d.x()) + cos(theta[0]) * T(d.y());
    return true;
  }
  Eigen::Vector2d d;
};

// Residual of one pair in front pixels: a + k * v'(phi) - front_row, with v' the side row turned
// by phi about the nose tip c: v' = c_v + sin(phi) (u - c_u) + cos(phi) (v - c_v).
struct HeightResidual {
  HeightResidual(const HeightPair& p, const Eigen::Vector2d& c) : p(p), c(c) {}
  template <typename T>
  bool operator()(const T* a, const T* k, const T* phi, T* r) const {
    const T v =
        T(c.y()) + sin(phi[0]) * T(p.side.x() - c.x()) + cos(phi[0]) * T(p.side.y() - c.y());
    r[0] = a[0] + k[0] * v - T(p.front_row);
    return true;
  }
  HeightPair p;
  Eigen::Vector2d c;
};

}  // namespace

double EstimateRollDegrees(const std::array<Eigen::Vector2d, 68>& L) {
  const int pairs[][2] = {{45, 36}, {42, 39}, {26, 17}, {22, 21}, {24, 19}, {35, 31},
                          {54, 48}, {16, 0},  {14, 2},  {12, 4},  {47, 40}, {43, 38}};
  double theta =
      std::atan2((L[42] + L[45] - L[36] - L[39]).y(), (L[42] + L[45] - L[36] - L[39]).x());
  ceres::Problem problem;
  for (const auto& p : pairs) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<LevelPair, 1, 1>(new LevelPair(L[p[0]], L[p[1]])),
        new ceres::HuberLoss(2.0), &theta);
  }
  ceres::Solver::Options o;
  o.max_num_iterations = 20;
  o.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  return theta * 180 / M_PI;
}

HeightFit FitSideHeights(const std::vector<HeightPair>& pairs, const Eigen::Vector2d& nose,
                         bool fit_pitch) {
  // Start from the top of the head and the nose tip.
  const HeightPair *top = nullptr, *tip = nullptr;
  for (const HeightPair& p : pairs) {
    if (p.name == "top") top = &p;
    if (p.name == "nose_tip") tip = &p;
  }
  double k = 1, a = 0, phi = 0;
  if (top && tip && std::abs(tip->side.y() - top->side.y()) > 1) {
    k = (tip->front_row - top->front_row) / (tip->side.y() - top->side.y());
    a = top->front_row - k * top->side.y();
  }
  ceres::Problem problem;
  for (const HeightPair& p : pairs) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<HeightResidual, 1, 1, 1, 1>(new HeightResidual(p, nose)),
        new ceres::HuberLoss(2.0), &a, &k, &phi);
  }
  if (fit_pitch) {
    problem.SetParameterLowerBound(&phi, 0, -0.35);  // 20 degrees: beyond that it is no profile
    problem.SetParameterUpperBound(&phi, 0, 0.35);
  } else {
    problem.SetParameterBlockConstant(&phi);
  }
  problem.SetParameterLowerBound(&k, 0, 0.2);
  problem.SetParameterUpperBound(&k, 0, 5.0);
  ceres::Solver::Options o;
  o.max_num_iterations = 30;
  o.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  return {a, k, phi * 180 / M_PI};
}

}  // namespace headclone::normalize
