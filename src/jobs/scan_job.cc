#include "jobs/scan_job.h"

#include <spdlog/spdlog.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/mesh_io.h"
#include "core/pyramid.h"
#include "core/stopwatch.h"

namespace headclone {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ScanViewOptions, render_size, find_orientation,
                                   roll_threshold_degrees)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ScanDepthOptions, neighbours, min_facing_cosine)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FineFitOptions, enabled, tolerance_mm, radius_mm)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SurfaceRefinementOptions, enabled, rounds, max_distance_mm,
                                   normal_agreement_cosine, smoothness, point_weight, hold_weight,
                                   max_samples, solver_tolerance, solver_max_iterations)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ScanPartOptions, ear_radius_mm, rigid_contact_mm,
                                   eye_follow_radius_mm, teeth_follow_radius_mm)

nlohmann::json OptionsJson(const ScanJobOptions& o) {
  nlohmann::json j = {{"views", o.fit.views},
                      {"depths", o.fit.depths},
                      {"fine", o.fit.fine},
                      {"refine", o.fit.refine},
                      {"parts", o.fit.parts},
                      {"texture_size", o.fit.pipeline.texture.size},
                      {"texture_quality", o.output.jpeg_quality}};
  // Recorded when not the default, so that reports of the default set read as before.
  if (o.output.blendshapes != HeadOutputOptions().blendshapes)
    j["blendshapes"] = o.output.blendshapes;
  return j;
}

Status ScanJobOptions::Check() const {
  Status s = fit.Check();
  return s.ok() ? output.Check() : s;
}

Status ReadScan(const std::string& input, Mesh* scan) {
  MeshReadOptions options;
  options.image.max_pixels = kMaxScanTexturePixels;
  Status s = ReadMesh(input, scan, options);
  if (!s.ok()) return s;
  if (scan->num_faces() == 0) return Status::InputError(input + ": the scan has no faces");
  // The fit renders the scan's texture and samples it for the head's: more than
  // kMaxScanTextureSide a side adds memory (each copy a float image), not detail.
  for (Material& m : scan->materials) {
    if (m.texture.empty() || std::max(m.texture.width, m.texture.height) <= kMaxScanTextureSide)
      continue;
    const int w = m.texture.width, h = m.texture.height;
    while (std::max(m.texture.width, m.texture.height) > kMaxScanTextureSide)
      m.texture = Reduce(m.texture);
    spdlog::warn("{}: texture '{}' ({}x{}) reduced to {}x{} for fitting", input, m.texture_name, w,
                 h, m.texture.width, m.texture.height);
  }
  return Status::Ok();
}

Status ConvertScan(const ScanFitter& fitter, const GenericHead& head, const std::string& input,
                   const Mesh& scan, const std::string& folder, const HeadOutputOptions& output,
                   ScanJobSummary* result) {
  ScanJobSummary jr;
  ScanHead r;
  Status s = fitter.Run(scan, &r);
  if (!s.ok()) return Status(s.code(), input + ": " + s.message());
  for (const auto& [k, v] : r.head.seconds) jr.seconds[k] = v;
  jr.warnings = r.head.warnings;
  if (r.summary.refine_capped_rounds > 0) {
    jr.warnings.push_back("surface refinement: the solver stopped at its iteration cap in " +
                          std::to_string(r.summary.refine_capped_rounds) +
                          " round(s) before reaching its tolerance");
  }
  // The similarity from the scan's own coordinates to the head's (a rotation, a uniform scale
  // and a translation), as the fit composed it.
  const Eigen::Matrix4d& T = r.scan_to_head;
  nlohmann::json to_head = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) to_head.push_back({T(i, 0), T(i, 1), T(i, 2), T(i, 3)});
  const ScanFitSummary& sm = r.summary;
  nlohmann::json orientation = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    orientation.push_back({sm.orientation(i, 0), sm.orientation(i, 1), sm.orientation(i, 2)});
  const nlohmann::json extra{
      {"input", input},
      {"options", OptionsJson(ScanJobOptions{fitter.options(), output})},
      {"scan",
       {{"vertices", scan.num_vertices()},
        {"triangles", scan.num_faces()},
        {"open_boundary", sm.open_scan},
        {"textured", !scan.UV.size() ? false : true},
        {"vertex_colours", scan.C.rows() > 0},
        {"orientation", orientation},
        {"orientation_searched", sm.orientation_searched},
        {"face_confidence", sm.face_confidence},
        {"roll_degrees_undone", sm.roll_degrees},
        {"scan_to_head", to_head},
        {"scale_mm_per_scan_unit", std::cbrt(T.topLeftCorner<3, 3>().determinant())}}},
      {"range_features",
       {{"front_depths_from_scan", sm.front_depths},
        {"depth_neighbours", fitter.options().depths.neighbours},
        {"side_points_dropped", sm.side_points_dropped}}},
      {"fine_fit",
       {{"reliable_points", sm.reliable_points},
        {"triangles", sm.fine_triangles},
        {"big_triangles", sm.fine_big_triangles},
        {"vertices_projected", sm.fine_vertices}}},
      {"refine",
       {{"enabled", fitter.options().refine.enabled},
        {"vertices_pulled", sm.refined_vertices},
        {"solver_iterations", sm.refine_iterations},
        {"solver_capped_rounds", sm.refine_capped_rounds},
        {"rms_distance_mm", sm.refine_rms_mm}}}};
  const Stopwatch write_watch;
  if (!(s = WriteHeadOutputs(folder, head, r.head, fitter.renderer(), output, extra, &jr.report))
           .ok())
    return s;
  jr.seconds["write"] = write_watch.Seconds();
  *result = std::move(jr);
  return Status::Ok();
}

Status RunScanJob(const std::string& input, const std::string& folder,
                  const ScanJobOptions& options, ScanJobSummary* summary) {
  Status s = options.Check();
  if (!s.ok()) return s;
  Mesh scan;
  if (!(s = ReadScan(input, &scan)).ok()) return s;
  GenericHead head;
  if (!(s = LoadGenericHead(DefaultGenericModelsFolder(), &head)).ok()) return s;
  std::unique_ptr<ScanFitter> fitter;
  if (!(s = ScanFitter::Create(head, options.fit, &fitter)).ok()) return s;
  bool created = false;
  if (!(s = MakeOutputFolder(folder, &created)).ok()) return s;
  FolderLock lock;
  if (!(s = FolderLock::Acquire(folder, "scan", &lock)).ok()) return s;
  if (!(s = ConvertScan(*fitter, head, input, scan, folder, options.output, summary)).ok()) {
    std::error_code ec;
    if (created) std::filesystem::remove_all(folder, ec);
    return s;
  }
  return Status::Ok();
}

}  // namespace headclone
