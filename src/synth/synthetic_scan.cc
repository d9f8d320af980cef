#include "synth/synthetic_scan.h"

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace headclone {

Mesh SyntheticScan(const Mesh& head, double scale, const Eigen::Matrix3d& R,
                   const Eigen::Vector3d& t, bool front_only) {
  std::vector<int> faces;
  for (int f = 0; f < head.num_faces(); ++f) {
    const std::string& part = head.parts[head.face_part[f]].name;
    if (part.rfind("teeth", 0) == 0) continue;
    if (front_only) {
      const Eigen::Vector3d a = head.V.row(head.F(f, 0)), b = head.V.row(head.F(f, 1)),
                            c = head.V.row(head.F(f, 2));
      if ((b - a).cross(c - a).normalized().z() <= 0) continue;
    }
    faces.push_back(f);
  }
  std::vector<int> remap(head.num_vertices(), -1);
  Mesh scan;
  std::vector<int> keep;
  for (int f : faces)
    for (int k = 0; k < 3; ++k)
      if (remap[head.F(f, k)] < 0)
        remap[head.F(f, k)] = static_cast<int>(keep.size()), keep.push_back(head.F(f, k));
  scan.V.resize(keep.size(), 3);
  for (size_t i = 0; i < keep.size(); ++i)
    scan.V.row(i) = (R * (scale * head.V.row(keep[i]).transpose()) + t).transpose();
  scan.F.resize(faces.size(), 3);
  for (size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k) scan.F(i, k) = remap[head.F(faces[i], k)];
  scan.C = Eigen::MatrixXf::Constant(keep.size(), 3, 0.8f);
  for (int f : faces) {
    const Material& m = head.materials[head.parts[head.face_part[f]].material];
    for (int k = 0; k < 3; ++k) scan.C.row(remap[head.F(f, k)]) = m.base_color.transpose();
  }
  scan.materials.assign(1, Material());
  scan.parts.assign(1, Part{"scan", 0});
  scan.face_part = Eigen::VectorXi::Zero(faces.size());
  return scan;
}

}  // namespace headclone
