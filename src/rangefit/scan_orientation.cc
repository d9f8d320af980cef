#include "rangefit/scan_orientation.h"

#include <Eigen/LU>

#include "render/studio_photos.h"

namespace headclone {

namespace {

// The 24 rotations that map coordinate axes onto coordinate axes, the identity first.
std::vector<Eigen::Matrix3d> AxisRotations() {
  std::vector<Eigen::Matrix3d> out{Eigen::Matrix3d::Identity()};
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
      for (int r = 0; r < 3; ++r) R(r, p[r]) = (signs >> r) & 1 ? -1 : 1;
      if (R.determinant() < 0 || R.isIdentity()) continue;
      out.push_back(R);
    }
  }
  return out;
}

// Which way the scan's faces wind, from the vertices a front view sees: their normals (from the
// face winding) should point toward the camera.
int Winding(const Mesh& scan, const Camera& cam, const RenderResult& rr) {
  const Eigen::MatrixXd N = ComputeVertexNormals(scan.V, scan.F);
  const Eigen::Vector3d toward = cam.rotation.row(2).transpose();
  const double tol = 2.0 / cam.pixels_per_unit;
  int pos = 0, neg = 0;
  for (int v = 0; v < scan.num_vertices(); ++v) {
    const Eigen::Vector3d p = scan.V.row(v).transpose();
    const Eigen::Vector2d px = cam.Project(p);
    const int x = static_cast<int>(px.x()), y = static_cast<int>(px.y());
    if (x < 0 || y < 0 || x >= rr.width || y >= rr.height || N.row(v).squaredNorm() == 0) continue;
    if (cam.Depth(p) > rr.DepthAt(x, y) + tol) continue;
    (N.row(v).dot(toward) > 0 ? pos : neg)++;
  }
  if (pos > 4 * neg) return 1;
  if (neg > 4 * pos) return -1;
  return 0;
}

}  // namespace

Mesh RotatedAbout(const Mesh& m, const Eigen::Matrix3d& R, const Eigen::Vector3d& about) {
  Mesh out = m;
  out.V = ((m.V.rowwise() - about.transpose()) * R.transpose()).rowwise() + about.transpose();
  out.N.resize(0, 3);
  return out;
}

Status FindScanOrientation(const PhotoPipeline& pipeline, const Mesh& scan,
                           const ScanViewOptions& options, Eigen::Matrix3d* R_out, ScanViews* views,
                           ScanFitSummary* summary) {
  const Eigen::Vector3d about = ComputeBoundingBox(scan.V).center();
  const std::vector<Eigen::Matrix3d> candidates =
      options.find_orientation ? AxisRotations()
                               : std::vector<Eigen::Matrix3d>{Eigen::Matrix3d::Identity()};
  double best = -1e300;
  Eigen::Matrix3d best_R = Eigen::Matrix3d::Identity();
  Eigen::Vector4i best_box = Eigen::Vector4i::Zero();
  Camera best_probe;
  for (size_t c = 0; c < candidates.size(); ++c) {
    const Mesh m = c == 0 ? scan : RotatedAbout(scan, candidates[c], about);
    const Camera probe = FrameBox(ComputeBoundingBox(m.V), View::kFront, 512, 512, 1.05);
    RenderResult rr;
    RenderOptions lit = StudioLighting();
    lit.samples = 1;         // enough to find a face
    lit.max_anisotropy = 1;  // (anisotropic filtering would double the probe's time)
    Status s = pipeline.renderer()->Render(m, probe, lit, &rr);
    if (!s.ok()) return s;
    const auto faces = pipeline.FindFaces(rr.color);
    if (!faces.empty() && faces[0].confidence > best) {
      best = faces[0].confidence;
      best_R = candidates[c];
      best_box = faces[0].box;
      best_probe = probe;
      views->winding = Winding(m, probe, rr);
    }
    if (c == 0 && best > 0) break;  // the scan's own axes show a face: the convention holds
    if (c == 0) summary->orientation_searched = true;
  }
  if (best == -1e300) {
    return Status::ProcessingError(
        "no frontal face found in the scan's front view, nor in any axis-aligned orientation");
  }
  *R_out = best_R;
  summary->face_confidence = best;
  views->probe = best_probe;
  views->box = best_box;
  return Status::Ok();
}

}  // namespace headclone
