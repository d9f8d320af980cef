// photo_matrix_bench: the photo path on synthetic subjects photographed the way people photograph
// each other (issue #21 item 6), as JSON on stdout. Each cell changes one thing from the studio
// pair (orthographic cameras, the side view at 90 degrees, a plain backdrop):
// - pinhole cameras at 0.5, 1 and 2 m from the face, each framing the head as the studio camera
//   does (so the nearer camera has the wider lens: only the perspective changes);
// - at 1 m: the side view at 65, 80 and 100 degrees of yaw from the front view (the camera
//   turned about the head's vertical axis toward the subject's front or back), the head pitched
//   by plus and minus 10 degrees in the side photo, rolled by plus and minus 10 in the front one,
//   and a room behind the head (synth/room_backdrop) in the front photo, in both photos, and in
//   both with the side view at 80 degrees.
// For each cell and subject: the median vertex error of the clone against its subject
// (eval/shape_error: scale and translation aligned), with the cameras `headclone photos` assumes
// by default (orthographic) and with the true focal length (as `--focal-mm` or the EXIF give
// it), beside the unfitted generic head's; a refused pair is counted with its message.
// Not in the matrix: collars, beards, glasses and long hair (the synthetic subjects have none).
//
// Usage: photo_matrix_bench [--subjects N] [--size PX] [--only NAME]
// --only NAME: just the cell NAME ("1 m"), or with a final * the cells whose names start so
// ("1 m, side*").

#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "bench_common.h"
#include "eval/shape_error.h"
#include "pipeline/photo_pipeline.h"
#include "render/studio_photos.h"
#include "synth/random_subject.h"
#include "synth/room_backdrop.h"
#include "synth/turned_mesh.h"

namespace headclone {
namespace {

struct Cell {
  std::string name;
  double distance_m = 0;  ///< camera to the face; 0: orthographic (the studio pair)
  double side_yaw = 90;   ///< degrees between the two views' directions
  double side_pitch = 0;  ///< the head pitched (chin down > 0) in the side photo, degrees
  double front_roll = 0;  ///< the head rolled in the front photo, degrees
  bool front_room = false, side_room = false;
};

std::vector<Cell> Matrix() {
  std::vector<Cell> cells = {{"studio (orthographic, 90 degrees)", 0}};
  for (double d : {0.5, 1.0, 2.0}) {
    std::ostringstream name;
    name << d << " m";
    cells.push_back({name.str(), d});
  }
  for (double yaw : {65.0, 80.0, 100.0})
    cells.push_back({"1 m, side yaw " + std::to_string(static_cast<int>(yaw)), 1.0, yaw});
  for (double p : {10.0, -10.0})
    cells.push_back({"1 m, side pitch " + std::to_string(static_cast<int>(p)), 1.0, 90, p});
  for (double r : {10.0, -10.0})
    cells.push_back({"1 m, front roll " + std::to_string(static_cast<int>(r)), 1.0, 90, 0, r});
  cells.push_back({"1 m, room behind the front", 1.0, 90, 0, 0, true, false});
  cells.push_back({"1 m, room behind both", 1.0, 90, 0, 0, true, true});
  cells.push_back({"1 m, room behind both, side yaw 80", 1.0, 80, 0, 0, true, true});
  return cells;
}

Status CellPhotos(OffscreenRenderer* renderer, const Mesh& subject, const Cell& c, int size,
                  unsigned seed, Image* front, Image* side, double* focal_35mm) {
  const BoundingBox box = ComputeBoundingBox(subject.V);
  const RenderOptions light = StudioLighting();
  const Camera fc = PhotoSetupCamera(box, 0, 1000 * c.distance_m, size);
  const Camera sc = PhotoSetupCamera(box, c.side_yaw, 1000 * c.distance_m, size);
  RenderResult r;
  Status s =
      renderer->Render(Turned(subject, Eigen::Vector3d::UnitZ(), c.front_roll), fc, light, &r);
  if (!s.ok()) return s;
  *front = std::move(r.color);
  // Chin down: a turn about +x by a positive angle (y up, z out of the face).
  if (!(s = renderer->Render(Turned(subject, Eigen::Vector3d::UnitX(), c.side_pitch), sc, light,
                             &r))
           .ok())
    return s;
  *side = std::move(r.color);
  std::vector<char> truth;
  if (c.front_room) *front = InARoom(*front, seed, &truth);
  if (c.side_room) *side = InARoom(*side, seed + 100, &truth);
  *focal_35mm = Focal35mm(fc);
  return Status::Ok();
}

// The clone's 3D feature points against the subject's (scale and translation aligned), per
// point group: the median distance and the mean signed offset along x, y and z (mm).
nlohmann::json PointErrors(const GenericHead& head, const PhotoHead& r, const RandomSubject& s) {
  const Similarity fit = FitScaleTranslation(r.fitted_points, s.feature_points);
  const Eigen::MatrixXd p = fit.Apply(r.fitted_points);
  std::map<std::string, std::vector<double>> dist;
  std::map<std::string, Eigen::Vector3d> sum;
  std::map<std::string, int> n;
  for (size_t i = 0; i < head.points.size(); ++i) {
    const std::string& g = head.points[i].group;
    const Eigen::Vector3d d = (p.row(i) - s.feature_points.row(i)).transpose();
    dist[g].push_back(d.norm());
    if (!sum.count(g)) sum[g] = Eigen::Vector3d::Zero();
    sum[g] += d;
    ++n[g];
  }
  nlohmann::json j;
  for (const auto& [g, v] : dist) {
    const Eigen::Vector3d m = sum[g] / n[g];
    j[g] = {{"median_mm", bench::Median(v)}, {"mean_offset_mm", {m.x(), m.y(), m.z()}}};
  }
  return j;
}

int Run(int subjects, int size, const std::string& only) {
  GenericHead head;
  Status s = LoadGenericHead(DefaultGenericModelsFolder(), &head);
  SubjectGenerator generator;
  if (s.ok()) s = SubjectGenerator::Create(head, &generator);
  std::unique_ptr<OffscreenRenderer> renderer;
  if (s.ok()) s = OffscreenRenderer::Create(&renderer);
  if (!s.ok()) return bench::Fail(s, 3);
  // One pipeline per camera model (creation calibrates on the generic head's photos).
  std::map<double, std::unique_ptr<PhotoPipeline>> pipelines;
  auto pipeline_for = [&](double focal_35mm) -> const PhotoPipeline* {
    auto& p = pipelines[focal_35mm];
    if (!p) {
      PhotoPipelineOptions o;
      o.cameras.front_focal_35mm = o.cameras.side_focal_35mm = focal_35mm;
      const Status c = PhotoPipeline::Create(head, o, &p);
      if (!c.ok()) throw StatusError{c};
    }
    return p.get();
  };
  nlohmann::json out, cells = nlohmann::json::array();
  for (const Cell& c : Matrix()) {
    const bool prefix = !only.empty() && only.back() == '*';
    if (!only.empty() && c.name != only &&
        !(prefix && c.name.compare(0, only.size() - 1, only, 0, only.size() - 1) == 0))
      continue;
    nlohmann::json cell = {{"cell", c.name},
                           {"distance_m", c.distance_m},
                           {"side_yaw", c.side_yaw},
                           {"side_pitch", c.side_pitch},
                           {"front_roll", c.front_roll},
                           {"front_room", c.front_room},
                           {"side_room", c.side_room}};
    std::map<std::string, std::vector<double>> errors;
    for (int k = 0; k < subjects; ++k) {
      const unsigned seed = 1 + k;
      RandomSubject subject;
      if (!(s = generator.Make(seed, {}, &subject)).ok()) return bench::Fail(s, 3);
      Image front, side;
      double focal = 0;
      if (!(s = CellPhotos(renderer.get(), subject.mesh, c, size, seed, &front, &side, &focal))
               .ok())
        return bench::Fail(s, 3);
      errors["generic_head_mm"].push_back(
          MeasureShapeError(head, head.mesh.V, subject.mesh.V).median);
      cell["focal_35mm"] = focal;
      for (const auto& [label, f] :
           {std::pair<std::string, double>{"default_cameras", 0.0}, {"true_focal", focal}}) {
        if (label == "true_focal" && focal == 0) continue;
        PhotoHead r;
        const Status run = pipeline_for(f)->Run(front, side, &r);
        if (!run.ok()) {
          cell[label + "_refused"].push_back(run.message());
          continue;
        }
        errors[label + "_mm"].push_back(MeasureShapeError(head, r.mesh.V, subject.mesh.V).median);
        errors[label + "_pitch_degrees"].push_back(r.photos.side_m.pitch_degrees);
        cell[label + "_warnings"].push_back(r.warnings);
        cell[label + "_points"].push_back(PointErrors(head, r, subject));
      }
    }
    for (const auto& [key, v] : errors) {
      cell[key] = v;
      cell[key + "_median"] = bench::Median(v);
    }
    std::fprintf(
        stderr, "%s: default %.2f, true focal %.2f, generic %.2f mm\n", c.name.c_str(),
        errors.count("default_cameras_mm") ? bench::Median(errors["default_cameras_mm"]) : NAN,
        errors.count("true_focal_mm") ? bench::Median(errors["true_focal_mm"]) : NAN,
        bench::Median(errors["generic_head_mm"]));
    cells.push_back(cell);
  }
  out["cells"] = cells;
  out["subjects"] = subjects;
  out["photo_size"] = size;
  return bench::PrintJson(out);
}

}  // namespace
}  // namespace headclone

int main(int argc, char** argv) {
  using namespace headclone;
  int subjects = 3, size = 1024;
  std::string cells;
  return bench::RunBench(
      argc, argv, "Usage: photo_matrix_bench [--subjects N] [--size PX] [--only NAME]",
      {bench::IntOption("--subjects", &subjects, 1), bench::IntOption("--size", &size, 256),
       bench::TextOption("--only", &cells)},
      [&] { return Run(subjects, size, cells); });
}
