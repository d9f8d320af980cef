#include "eval/head_accuracy.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <string>

#include "rangefit/scan_index.h"

namespace headclone {

nlohmann::json HeadAccuracy(const GenericHead& head, const Eigen::MatrixXd& positions,
                            const Mesh& scan, const std::vector<Eigen::Vector3d>& scan_marks,
                            const std::vector<int>& head_marks, const Eigen::Vector3d& scan_nose,
                            double mm_per_unit, const AccuracyOptions& options) {
  // The head's visible surface: skin, hair and the eyeballs (closed lids on a scan lie over them).
  std::vector<Eigen::Vector3i> faces;
  for (int f = 0; f < head.mesh.num_faces(); ++f) {
    const std::string& part = head.mesh.parts[head.mesh.face_part[f]].name;
    if (part == "skin" || part == "hair" || part == "eye_l" || part == "eye_r")
      faces.emplace_back(head.mesh.F.row(f));
  }
  Eigen::MatrixXi F(faces.size(), 3);
  for (size_t i = 0; i < faces.size(); ++i) F.row(i) = faces[i].transpose();
  SurfaceIndex surface;
  if (!SurfaceIndex::Build(positions, F, &surface).ok()) return {};
  Eigen::Matrix4d T = options.start;
  if (T.isZero()) {
    Eigen::Matrix3Xd src(3, head_marks.size()), dst(3, head_marks.size());
    for (size_t i = 0; i < head_marks.size(); ++i) {
      src.col(i) = positions.row(head.points[head_marks[i]].vertex).transpose();
      dst.col(i) = scan_marks[i];
    }
    T = Eigen::umeyama(src, dst, true);
  }
  const double face_r = 95.0 / mm_per_unit, head_r = 130.0 / mm_per_unit;
  std::vector<Eigen::Vector3d> face, whole;
  for (int v = 0; v < scan.V.rows(); ++v) {
    const Eigen::Vector3d p = scan.V.row(v).transpose();
    if ((p - scan_nose).norm() < face_r) face.push_back(p);
    if ((p - scan_nose).norm() < head_r) whole.push_back(p);
  }
  if (face.size() < 100) {
    std::fprintf(stderr, "only %zu scan points near the nose tip (%g %g %g)\n", face.size(),
                 scan_nose.x(), scan_nose.y(), scan_nose.z());
    return {};
  }
  for (int it = 0; it < options.icp_iterations; ++it) {
    const Eigen::Matrix4d Ti = T.inverse();
    Eigen::Matrix3Xd a(3, face.size()), b(3, face.size());
    for (size_t i = 0; i < face.size(); ++i) {
      a.col(i) = surface.Closest((Ti * face[i].homogeneous()).hnormalized()).point;
      b.col(i) = face[i];
    }
    T = Eigen::umeyama(a, b, true);
  }
  const double s = std::cbrt(T.topLeftCorner<3, 3>().determinant());
  auto distances = [&](const std::vector<Eigen::Vector3d>& pts) {
    const Eigen::Matrix4d Ti = T.inverse();
    std::vector<double> d;
    for (const auto& p : pts)
      d.push_back(surface.Closest((Ti * p.homogeneous()).hnormalized()).distance * s * mm_per_unit);
    std::sort(d.begin(), d.end());
    return d;
  };
  const auto df = distances(face), dw = distances(whole);
  const double eye = 91.0;
  return {{"face_median_mm", df[df.size() / 2]},
          {"face_p90_mm", df[df.size() * 9 / 10]},
          {"whole_head_median_mm", dw[dw.size() / 2]},
          {"face_median_eye_units", df[df.size() / 2] / eye},
          {"face_p90_eye_units", df[df.size() * 9 / 10] / eye},
          {"whole_head_median_eye_units", dw[dw.size() / 2] / eye},
          {"face_points", face.size()},
          {"whole_head_points", whole.size()}};
}

}  // namespace headclone
