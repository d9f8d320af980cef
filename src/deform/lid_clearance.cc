#include "deform/lid_clearance.h"

#include <Eigen/Dense>
#include <algorithm>

namespace headclone {
namespace {

// Skin vertices further than this outside the generic eyeball are never moved.
constexpr double kReachMm = 4.0;

// The least-squares sphere through the points (|p - c|^2 = r^2, linear in c and r^2 - |c|^2).
void FitSphere(const Eigen::MatrixXd& V, const std::vector<int>& idx, Eigen::Vector3d* centre,
               double* radius) {
  Eigen::MatrixXd A(idx.size(), 4);
  Eigen::VectorXd b(idx.size());
  for (size_t i = 0; i < idx.size(); ++i) {
    const Eigen::Vector3d p = V.row(idx[i]).transpose();
    A.row(i) << 2 * p.transpose(), 1.0;
    b(i) = p.squaredNorm();
  }
  const Eigen::Vector4d x = A.colPivHouseholderQr().solve(b);
  *centre = x.head<3>();
  *radius = std::sqrt(std::max(0.0, x(3) + centre->squaredNorm()));
}

}  // namespace

LidClearance LidClearance::Create(const Mesh& generic, double clearance_mm) {
  LidClearance lc;
  const std::vector<int> skin = PartVertices(generic, {"skin"});
  for (const char* part : {"eye_l", "eye_r"}) {
    Eye e;
    e.ball = PartVertices(generic, {part});
    if (e.ball.size() < 4) continue;
    e.spread = MeanAndSpread(generic.V, e.ball, &e.mean);
    FitSphere(generic.V, e.ball, &e.centre, &e.radius);
    for (int v : skin) {
      const double outside = (generic.V.row(v).transpose() - e.centre).norm() - e.radius;
      if (outside > kReachMm) continue;
      e.skin.push_back(v);
      e.clearance.push_back(std::clamp(outside, 0.0, clearance_mm));
    }
    lc.eyes_.push_back(std::move(e));
  }
  return lc;
}

int LidClearance::Apply(Eigen::MatrixXd* V) const {
  int moved = 0;
  for (const Eye& e : eyes_) {
    // The eyeball was placed by a scale and a translation: its mean and spread give both.
    Eigen::Vector3d mean;
    const double spread = MeanAndSpread(*V, e.ball, &mean);
    const double s = e.spread > 0 ? spread / e.spread : 1.0;
    const Eigen::Vector3d centre = mean + s * (e.centre - e.mean);
    for (size_t k = 0; k < e.skin.size(); ++k) {
      const Eigen::Vector3d d = V->row(e.skin[k]).transpose() - centre;
      const double least = s * (e.radius + e.clearance[k]), dist = d.norm();
      if (dist >= least || dist < 1e-9) continue;
      V->row(e.skin[k]) = (centre + d * (least / dist)).transpose();
      ++moved;
    }
  }
  return moved;
}

}  // namespace headclone
