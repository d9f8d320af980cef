#include "cli/photo_outputs.h"

#include <algorithm>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/mesh_io.h"
#include "core/pyramid.h"

namespace headclone::cli {
namespace fs = std::filesystem;

namespace {
nlohmann::json Px(const Eigen::Vector2d& p) {
  return {std::round(p.x() * 100) / 100, std::round(p.y() * 100) / 100};
}

Image Fit512(const Image& img) {
  Image out = img;
  while (out.height > 600) out = Reduce(out);
  return out;
}
}  // namespace

nlohmann::json ShapeErrorJson(const GenericHead& head, const Eigen::MatrixXd& a,
                              const Eigen::MatrixXd& b) {
  const ShapeError e = MeasureShapeError(head, a, b);
  return {{"median", e.median}, {"p90", e.p90}, {"max", e.max}};
}

Status WritePhotoOutputs(const std::string& folder, const GenericHead& head, const PhotoHead& r,
                         OffscreenRenderer* renderer, const nlohmann::json& extra,
                         nlohmann::json* report_out) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return Status::OutputError(folder + ": cannot create the output folder: " + ec.message());
  const fs::path dir(folder);
  MeshWriteOptions wo;
  Status s = WriteMesh((dir / "head.glb").string(), r.mesh, wo);
  if (s.ok()) s = WriteMesh((dir / "head.wrl").string(), r.mesh, wo);
  if (!s.ok()) return s;

  // features.json: every point, both views, with where it came from; and the 3D points.
  nlohmann::json pts = nlohmann::json::array();
  for (size_t i = 0; i < head.points.size(); ++i) {
    const DetectedPoint& d = r.features.points[i];
    nlohmann::json j{{"name", head.points[i].name}, {"fdp", head.points[i].fdp}};
    if (d.in_front) {
      j["front"] = {{"px", Px(d.front_px)},
                    {"confidence", d.front_confidence},
                    {"anchored", d.front_anchored},
                    {"source", d.front_source}};
    }
    if (d.in_side) {
      j["side"] = {{"px", Px(d.side_px)},
                   {"confidence", d.side_confidence},
                   {"anchored", d.side_anchored},
                   {"source", d.side_source}};
    }
    const Eigen::Vector3d p = r.fitted_points.row(i).transpose();
    j["point3d"] = {std::round(p.x() * 1000) / 1000, std::round(p.y() * 1000) / 1000,
                    std::round(p.z() * 1000) / 1000};
    j["point3d_source"] = r.points3d.source[i];
    pts.push_back(j);
  }
  nlohmann::json features{
      {"description",
       "Detected feature points (pixels of the normalized photos; the side photo "
       "is mirrored when it faced right) and 3D points in the generic head's space (mm)."},
      {"side_mirrored", r.photos.side_frame.mirrored},
      {"points", pts}};
  s = WriteTextFileAtomically((dir / "features.json").string(), features.dump(1) + "\n");
  if (!s.ok()) return s;

  // preview.png: both photos with the points, and renders of the result.
  std::vector<Image> tiles;
  auto draw = [&](Image img, bool side) {
    for (size_t i = 0; i < head.points.size(); ++i) {
      const DetectedPoint& d = r.features.points[i];
      if (side ? !d.in_side : !d.in_front) continue;
      const double conf = side ? d.side_confidence : d.front_confidence;
      const Eigen::Vector3f c = conf > 0.8   ? Eigen::Vector3f(0.1f, 0.8f, 0.2f)
                                : conf > 0.5 ? Eigen::Vector3f(0.95f, 0.75f, 0.1f)
                                             : Eigen::Vector3f(0.9f, 0.2f, 0.2f);
      DrawDisc(&img, side ? d.side_px : d.front_px, 3.5, c);
    }
    return Fit512(img);
  };
  tiles.push_back(draw(r.photos.front, false));
  if (r.photos.has_side) tiles.push_back(draw(r.photos.side, true));
  const BoundingBox box = ComputeBoundingBox(r.mesh.V);
  for (View v : {View::kFront, View::kSide, View::kThreeQuarter}) {
    RenderResult rr;
    s = renderer->Render(r.mesh, FrameBox(box, v, tiles[0].height, tiles[0].height, 1.1),
                         RenderOptions(), &rr);
    if (!s.ok()) return s;
    tiles.push_back(rr.color);
  }
  s = WriteImage((dir / "preview.png").string(), HorizontalConcat(tiles, {1, 1, 1}));
  if (!s.ok()) return s;

  nlohmann::json report = extra;
  report["stages"] = nlohmann::json::object();
  double total = 0;
  for (const auto& [k, v] : r.seconds) {
    report["stages"][k] = {{"status", "ok"}, {"seconds", v}};
    total += v;
  }
  report["stages"]["texture"] = {
      {"status", "not built yet: the head is written untextured (issue #5)"}};
  report["seconds_total"] = total;
  report["warnings"] = r.warnings;
  report["side_used"] = r.points3d.side_used;
  report["side_mirrored"] = r.photos.side_frame.mirrored;
  report["front_roll_degrees"] = r.photos.front_m.roll_degrees;
  report["frames"] = {
      {"front_mm_per_pixel", r.photos.front_frame.mm_per_pixel},
      {"side_mm_per_pixel", r.photos.has_side ? r.photos.side_frame.mm_per_pixel : 0.0},
      {"side_chin_px", Px(r.photos.side_m.chin)},
      {"side_nose_tip_px", Px(r.photos.side_m.nose_tip)},
      {"front_chin_px", Px(r.photos.front_m.landmarks[8])}};
  int landmarks = 0, silhouette = 0, profile = 0, wireframe = 0;
  for (const auto& d : r.features.points) {
    landmarks += d.front_source == "landmark";
    silhouette += d.front_source == "silhouette";
    wireframe += d.front_source == "wireframe";
    profile += d.side_source == "profile";
  }
  report["feature_points"] = {{"total", head.points.size()},
                              {"front_landmark", landmarks},
                              {"front_silhouette", silhouette},
                              {"front_wireframe", wireframe},
                              {"side_profile", profile}};
  report["mesh"] = {{"vertices", r.mesh.num_vertices()}, {"triangles", r.mesh.num_faces()}};
  report["outputs"] = {"head.glb", "head.wrl", "features.json", "report.json", "preview.png"};
  s = WriteTextFileAtomically((dir / "report.json").string(), report.dump(2) + "\n");
  if (report_out) *report_out = report;
  return s;
}

}  // namespace headclone::cli
