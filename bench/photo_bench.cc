// photo_bench: accuracy and speed of `headclone photos` on ../shared/data/bench/lps (renders of a
// real textured scan), as JSON on stdout.
//
// Accuracy protocol (issue #4): the pipeline never sees camera.json; the benchmark uses it to put
// the detected outer eye corners, nose tip and chin into scan coordinates. That gives the scale
// (the outer eye-corner distance is taken as 91 mm) and an initial alignment. Then a similarity
// ICP of the scan's face points (within 95 mm of the nose tip) against the head's skin, hair and
// eyes (eval/head_accuracy.h). Reported:
// scan-to-mesh distances, face median and p90 and whole-head median (scan points within 130 mm
// of the nose tip), in mm and in eye-corner units; the same for the unfitted generic head.
// Speed: cold (models loaded, calibration; also without the texture stage) and warm per-stage
// times, peak memory.
// Texture (issue #5): PSNR/SSIM of the unlit re-render with the recovered cameras against the
// photos over the face, the seam gradient ratio and the photo coverage of the mosaic.
//
// Usage: photo_bench [--data DIR] [--pair DIR]
// --pair DIR: a photo pair of the same scan instead of the studio renders (DIR/front.jpg,
// DIR/side.jpg and DIR/camera.json with pinhole cameras, e.g. ../shared/data/bench/lps-photo): the
// detected marks are put on the scan by casting their front pixels' rays through the true front
// camera; the face and head accuracy as above (no landmark or texture-fidelity figures).
// --focal-mm F: the cameras' 35 mm-equivalent focal length as `headclone photos --focal-mm`
// takes it (0: orthographic); default: as `headclone photos` chooses from the EXIF.

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bench_common.h"
#include "core/memory.h"
#include "core/mesh_io.h"
#include "eval/head_accuracy.h"
#include "eval/texture_fidelity.h"
#include "jobs/photo_cameras.h"
#include "peak_memory.h"
#include "pipeline/photo_pipeline.h"
#include "rangefit/scan_index.h"

namespace headclone {
namespace {

// Front-most scan surface under (x, y) in scan units (the front camera looks along -z), or NaN.
double ScanDepthAt(const Mesh& scan, double x, double y) {
  double best = std::numeric_limits<double>::quiet_NaN();
  for (int f = 0; f < scan.num_faces(); ++f) {
    const Eigen::Vector3d a = scan.V.row(scan.F(f, 0)), b = scan.V.row(scan.F(f, 1)),
                          c = scan.V.row(scan.F(f, 2));
    const double d = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(d) < 1e-15) continue;
    const double u = ((b.x() - x) * (c.y() - y) - (c.x() - x) * (b.y() - y)) / d,
                 v = ((c.x() - x) * (a.y() - y) - (a.x() - x) * (c.y() - y)) / d, w = 1 - u - v;
    if (u < 0 || v < 0 || w < 0) continue;
    const double z = u * a.z() + v * b.z() + w * c.z();
    if (!(z <= best)) best = z;
  }
  return best;
}

// The studio pair's orthographic cameras (camera.json): pixels per scan unit, the scan's y at the
// photos' centre row and half the photos' size.
struct StudioCamera {
  double s = 0, cy = 0, half = 0;
};

// Landmark error of the detected features against the scan's projected geometry: each 3D
// feature point, mapped from the photos' frames into scan coordinates through the frames the
// normalization recovered and camera.json (no alignment fitted), against the scan: for points the
// front photo measured, the 2D offset is zero by construction, so the error is the depth against
// the scan's front-most surface under that pixel; for every point, the distance to the scan's
// surface. Medians per feature group and per 3D rule, in mm.
nlohmann::json FeatureErrors(const GenericHead& head, const PhotoHead& r, const Mesh& scan,
                             const StudioCamera& cam, double mm_per_unit) {
  SurfaceIndex surface;
  if (!SurfaceIndex::Build(scan.V, scan.F, &surface).ok()) return {};
  std::map<std::string, std::vector<double>> depth, dist;
  for (size_t i = 0; i < head.points.size(); ++i) {
    const Eigen::Vector3d q = r.points3d.points.row(i).transpose();
    const Eigen::Vector2d uf = r.photos.front_frame.ToPixel({q.x(), q.y()});
    const Eigen::Vector2d us = r.photos.side_frame.ToPixel({q.z(), q.y()});
    const Eigen::Vector3d p((uf.x() - cam.half) / cam.s, cam.cy - (uf.y() - cam.half) / cam.s,
                            -(us.x() - cam.half) / cam.s);
    const std::string& group = head.points[i].group;
    const double d = (surface.Closest(p).point - p).norm() * mm_per_unit;
    dist[group].push_back(d);
    dist["all"].push_back(d);
    const ViewPoint& f = r.features.points[i].front;
    if (!f.seen || f.source == PointSource::kWireframe) continue;
    const double z = ScanDepthAt(scan, p.x(), p.y());
    if (std::isnan(z)) continue;
    const double e = (p.z() - z) * mm_per_unit;
    depth[group].push_back(e);
    depth["all"].push_back(std::abs(e));
  }
  nlohmann::json j;
  for (const auto& [g, v] : dist) j["surface_distance_median_mm"][g] = bench::Median(v);
  for (const auto& [g, v] : depth) j["front_point_depth_error_median_mm"][g] = bench::Median(v);
  j["note"] = "depth error signed per group (+: in front of the scan), absolute for 'all'";
  return j;
}

// The nearest hit of the ray from `origin` along `dir` on the scan (Moller-Trumbore), or NaN.
Eigen::Vector3d CastRay(const Mesh& scan, const Eigen::Vector3d& origin,
                        const Eigen::Vector3d& dir) {
  double best = std::numeric_limits<double>::infinity();
  for (int f = 0; f < scan.num_faces(); ++f) {
    const Eigen::Vector3d a = scan.V.row(scan.F(f, 0)), b = scan.V.row(scan.F(f, 1)),
                          c = scan.V.row(scan.F(f, 2));
    const Eigen::Vector3d e1 = b - a, e2 = c - a, p = dir.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-15) continue;
    const Eigen::Vector3d q = origin - a;
    const double u = q.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d qq = q.cross(e1);
    const double v = dir.dot(qq) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = e2.dot(qq) / det;
    if (t > 0 && t < best) best = t;
  }
  if (!std::isfinite(best))
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return origin + best * dir;
}

// What the benchmark reads: camera.json, the generic head, the photos and the scan.
struct BenchInputs {
  bool photo_pair = false;  // a photo pair (--pair) rather than the studio renders
  nlohmann::json cam;
  StudioCamera studio;  // all 0 for a photo pair
  GenericHead head;
  std::string front_path, side_path;
  Image front, side;
  Mesh scan;
};

// The inputs from `lps` (the photos' folder) and the scan at `scan_path`.
Status LoadInputs(const std::string& lps, const std::string& scan_path, BenchInputs* in) {
  std::ifstream cam_in(lps + "/camera.json");
  if (!cam_in) return Status::InputError(lps + "/camera.json not found (pass --data or --pair)");
  in->cam = nlohmann::json::parse(cam_in);
  // The studio pair's orthographic cameras; a photo pair's pinhole cameras (camera.json's
  // `photos`), used to measure only.
  if (!in->photo_pair) {
    in->studio = {in->cam["pixels_per_unit"].get<double>(), in->cam["center_y"].get<double>(),
                  in->cam["size"].get<double>() / 2};
  }
  const std::string ext = in->photo_pair ? ".jpg" : ".png";
  in->front_path = lps + "/front" + ext;
  in->side_path = lps + "/side" + ext;
  Status st = LoadGenericHead(DefaultGenericModelsFolder(), &in->head);
  if (st.ok()) st = ReadImage(in->front_path, &in->front);
  if (st.ok()) st = ReadImage(in->side_path, &in->side);
  if (st.ok()) st = ReadMesh(scan_path, &in->scan);
  return st;
}

// The pipeline created and run on the inputs: the first (cold) run, then the warm ones (five on
// the studio pair, one on a photo pair), timed.
struct PipelineRuns {
  std::unique_ptr<PhotoPipeline> pipeline;
  PhotoHead cold, warm;  // warm: the last warm run's
  double create_s = 0, cold_s = 0;
  std::vector<double> warm_s;
};

// `cold_watch` started before anything of the pipeline's: creation, then creation plus the first
// run.
Status RunPipeline(const BenchInputs& in, const PhotoPipelineOptions& options,
                   const Stopwatch& cold_watch, PipelineRuns* runs) {
  Status st = PhotoPipeline::Create(in.head, options, &runs->pipeline);
  runs->create_s = cold_watch.Seconds();
  if (st.ok()) st = runs->pipeline->Run(in.front, in.side, &runs->cold);
  runs->cold_s = cold_watch.Seconds();
  if (!st.ok()) return st;
  runs->warm_s = bench::TimeRuns(in.photo_pair ? 1 : 5,
                                 [&] { runs->pipeline->Run(in.front, in.side, &runs->warm); });
  return Status::Ok();
}

// Scan coordinates of the detected front point `name`: on the studio pair (x, y) from
// camera.json and z the scan's front-most vertex there; on a photo pair the pixel's ray through
// the front camera onto the scan.
Eigen::Vector3d ScanPointOf(const BenchInputs& in, const PhotoHead& r, const std::string& name) {
  const Eigen::Vector2d px = r.features.points[in.head.FindPoint(name)].front.px;
  if (in.photo_pair) {
    const nlohmann::json& c = in.cam["photos"]["front"];
    Eigen::Matrix3d K, R;
    Eigen::Vector3d t;
    for (int i = 0; i < 3; ++i) {
      t[i] = c["t"][i];
      for (int j = 0; j < 3; ++j) K(i, j) = c["K"][i][j], R(i, j) = c["R"][i][j];
    }
    // The photo as normalized was scaled down; camera.json's pixel centres are at integer
    // coordinates, headclone's at + 0.5.
    const Eigen::Vector2d full = px / r.photos.front_m.photo_scale;
    const Eigen::Vector3d ray =
        R.transpose() * (K.inverse() * Eigen::Vector3d(full.x() - 0.5, full.y() - 0.5, 1));
    return CastRay(in.scan, -R.transpose() * t, ray.normalized());
  }
  const StudioCamera& cam = in.studio;
  const Mesh& scan = in.scan;
  const double x = (px.x() - cam.half) / cam.s, y = cam.cy - (px.y() - cam.half) / cam.s;
  double z = -1e300;
  for (int v = 0; v < scan.V.rows(); ++v)
    if (std::hypot(scan.V(v, 0) - x, scan.V(v, 1) - y) < 0.08) z = std::max(z, scan.V(v, 2));
  return Eigen::Vector3d(x, y, z);
}

// The accuracy of the fitted head and of the generic one against the scan (eval/head_accuracy.h),
// aligned through the marks' scan points; `mm_per_unit` receives the scale (the outer eye
// corners 91 mm apart).
nlohmann::json Accuracy(const BenchInputs& in, const PhotoHead& r, double* mm_per_unit) {
  const std::vector<std::string> marks = {"eye_outer_corner_l", "eye_outer_corner_r",
                                          "nose_tip",           "chin_bottom",
                                          "lip_corner_l",       "lip_corner_r"};
  std::vector<Eigen::Vector3d> scan_marks;
  std::vector<int> head_marks;
  for (const auto& m : marks) {
    scan_marks.push_back(ScanPointOf(in, r, m));
    head_marks.push_back(in.head.FindPoint(m));
  }
  const double eye_units = (scan_marks[0] - scan_marks[1]).head<2>().norm();
  *mm_per_unit = 91.0 / eye_units;
  nlohmann::json j;
  j["fitted"] =
      HeadAccuracy(in.head, r.mesh.V, in.scan, scan_marks, head_marks, scan_marks[2], *mm_per_unit);
  j["generic_head"] = HeadAccuracy(in.head, in.head.mesh.V, in.scan, scan_marks, head_marks,
                                   scan_marks[2], *mm_per_unit);
  j["mm_per_scan_unit"] = *mm_per_unit;
  return j;
}

// Cold and warm times, per stage and in all, and the peak memory.
nlohmann::json Speed(const BenchInputs& in, const PipelineRuns& runs) {
  // Cold for the shape alone (issue #4): creation plus the first run's stages before texture.
  double cold_shape_s = runs.create_s;
  for (const auto& [k, v] : runs.cold.seconds)
    if (k != "texture") cold_shape_s += v;
  nlohmann::json j = {
      {"cold_seconds", runs.cold_s},        {"create_seconds", runs.create_s},
      {"cold_shape_seconds", cold_shape_s}, {"warm_seconds_median", bench::Median(runs.warm_s)},
      {"peak_memory_mb", PeakMemoryMb()},   {"photo_size", {in.front.width, in.front.height}}};
  for (const auto& [k, v] : runs.warm.seconds) j["warm_stage_seconds"][k] = v;
  for (const auto& [k, v] : runs.pipeline->create_seconds()) j["create_part_seconds"][k] = v;
  for (const auto& [k, v] : runs.cold.seconds) j["cold_stage_seconds"][k] = v;
  return j;
}

// Texture fidelity (issue #5): the textured head re-rendered unlit against the photos (the
// studio pair's orthographic renders only), and the mosaic's seams and coverage.
Status Texture(const BenchInputs& in, const PipelineRuns& runs, nlohmann::json* out) {
  const PhotoHead& r = runs.warm;
  nlohmann::json fidelity;
  Status st = TextureFidelity(runs.pipeline->renderer(), in.head, r, &fidelity);
  if (!st.ok()) return st;
  nlohmann::json& j = *out;
  j["front"] = fidelity["front"];
  j["side"] = fidelity["side"];
  j["seam_gradient_ratio"] = r.texture.seam_gradient_ratio;
  j["boundary_step_ratio"] = r.texture.boundary_step_ratio;
  j["boundary_vertices"] = r.texture.boundary_vertices;
  j["photo_coverage"] = r.texture.photo_coverage;
  j["size"] = r.texture.image.width;
  const auto texture_s = r.seconds.find("texture");
  j["seconds"] = texture_s == r.seconds.end() ? 0.0 : texture_s->second;
  return Status::Ok();
}

int Run(const std::string& data, const std::string& pair, const std::string& focal_mm) {
  BenchInputs in;
  in.photo_pair = !pair.empty();
  const std::string lps = in.photo_pair ? pair : data + "/bench/lps";
  Status st = LoadInputs(lps, data + "/scans/lee-perry-smith/lps_full_scan.wrl", &in);
  if (!st.ok()) return bench::Fail(st, 3);
  const Stopwatch cold_watch;  // creation, then creation plus the first run
  // A photo pair's cameras as `headclone photos` chooses them (its EXIF or the default).
  PhotoPipelineOptions options;
  PhotoCameraChoice cameras;
  if (in.photo_pair) {
    std::optional<double> focal;
    if (!focal_mm.empty()) focal = std::stod(focal_mm);
    st = ChoosePhotoCameras(in.front_path, in.side_path, focal, &cameras);
    if (!st.ok()) return bench::Fail(st, 3);
    options.cameras = cameras.cameras;
  }
  PipelineRuns runs;
  if (!(st = RunPipeline(in, options, cold_watch, &runs)).ok()) return bench::Fail(st, 4);
  const PhotoHead& r = runs.warm;
  nlohmann::json out;
  double mm_per_unit = 1;
  out["accuracy"] = Accuracy(in, r, &mm_per_unit);
  if (in.photo_pair) {
    out["pair"] = pair;
    out["cameras"] = cameras.report;
    out["warnings"] = r.photos.warnings;
  } else {
    out["features"] = FeatureErrors(in.head, r, in.scan, in.studio, mm_per_unit);
  }
  out["speed"] = Speed(in, runs);
  if (in.photo_pair) return bench::PrintJson(out);
  if (!(st = Texture(in, runs, &out["texture"])).ok()) return bench::Fail(st, 4);
  return bench::PrintJson(out);
}

}  // namespace
}  // namespace headclone

int main(int argc, char** argv) {
  using namespace headclone;
  UseOneRetainingHeap();  // as the CLI does
  std::string data = bench::DefaultDataFolder();
  std::string pair, focal_mm;
  return bench::RunBench(argc, argv, "Usage: photo_bench [--data DIR] [--pair DIR [--focal-mm F]]",
                         {bench::TextOption("--data", &data), bench::TextOption("--pair", &pair),
                          bench::TextOption("--focal-mm", &focal_mm)},
                         [&] { return Run(data, pair, focal_mm); });
}
