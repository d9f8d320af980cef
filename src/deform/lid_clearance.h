#pragma once
// The eyelids kept in front of the eyeballs. The DFFD moves the lids with the photo's eye
// contour while the eyeballs stay rigid spheres placed by scale and translation (paper 2.3.1),
// so a lid can end up inside its eyeball and the sclera shows through the skin. After the fit,
// every skin vertex near an eyeball that came closer to its centre than the sphere plus a
// clearance is pushed out along the ray from the centre. The lids' and the eyes' rotations turn
// about (or near) the eyeball centre, so the clearance also holds when the lids close and the
// eyes look around.

#include <vector>

#include "core/mesh.h"

namespace headclone {

/// The least distance of the lids outside the eyeballs: the generic head's own lids keep 1.4 mm;
/// 1 mm leaves room for the linearized lid rotations of glTF morph targets (a 22-degree turn's
/// chord sags 0.3 mm).
inline constexpr double kLidClearanceMm = 1.0;

class LidClearance {
 public:
  /// `generic`: the generic head (parts "eye_l", "eye_r", "skin"); `clearance_mm`: the least
  /// distance of the skin outside an eyeball, at the generic head's scale (a generic lid already
  /// closer keeps its own distance).
  static LidClearance Create(const Mesh& generic, double clearance_mm);
  /// Moves the skin vertices of `V` (the generic topology, eyeballs already placed) that are too
  /// close to an eyeball; returns how many moved.
  int Apply(Eigen::MatrixXd* V) const;

 private:
  struct Eye {
    std::vector<int> ball;                             ///< the eyeball's vertices
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();    ///< their mean on the generic head
    double spread = 0;                                 ///< their RMS distance from it
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< the sphere's centre, generic head
    double radius = 0;
    std::vector<int> skin;          ///< skin vertices within reach of the eyeball
    std::vector<double> clearance;  ///< the distance each must keep, at the generic scale
  };
  std::vector<Eye> eyes_;
};

}  // namespace headclone
