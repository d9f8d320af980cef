#include "synth/turned_mesh.h"

#include <Eigen/Geometry>
#include <cmath>

namespace headclone {

Mesh Turned(const Mesh& mesh, const Eigen::Vector3d& axis, double degrees) {
  Mesh m = mesh;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(degrees * M_PI / 180.0, axis).toRotationMatrix();
  m.V = (mesh.V * R.transpose()).eval();
  return m;
}

}  // namespace headclone
