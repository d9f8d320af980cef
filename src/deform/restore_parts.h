#pragma once
// After the DFFD the eyes and teeth are restored to their generic shape and only placed by a
// translation and a uniform scale (paper section 2.3.1), so they stay round and rigid.

#include <Eigen/Core>
#include <vector>

namespace headclone {

struct PlacedPart {
  double scale = 1;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

/// Least-squares scale s and translation t with s * original + t ~ deformed over `vertices`;
/// writes s * original + t back into `deformed` for those vertices. Both are #V by 3.
PlacedPart RestorePartShape(const Eigen::MatrixXd& original, const std::vector<int>& vertices,
                            Eigen::MatrixXd* deformed);

}  // namespace headclone
