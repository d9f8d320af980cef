// scan_bench: accuracy and speed of `headclone scan` on the Lee Perry-Smith scans, as JSON on
// stdout.
//
// Accuracy (issue #7): the protocol of photo_bench (head_accuracy.h): marks are the fitted head's
// outer eye corners, nose tip, chin and lip corners carried back into the scan's coordinates by
// the fit's own scan -> head similarity; the scale takes the outer eye-corner distance as 91 mm;
// then a similarity ICP of the scan's face points against the head. Also reported without the
// ICP ("direct": the transform the fit produced), and for the coarse (DFFD) and fine-fit stages.
// Speed: fit time per scan (warm median of --repeat runs; reading the file separately), for both
// LPS scans and for the full scan subdivided twice (about 142k vertices).
//
// Usage: scan_bench [--data DIR] [--repeat N] [--smoothness W] [--rounds N] [--point-weight W]

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "bench_common.h"
#include "core/memory.h"
#include "core/mesh_io.h"
#include "eval/head_accuracy.h"
#include "eval/texture_fidelity.h"
#include "peak_memory.h"
#include "rangefit/range_fit.h"

namespace headclone {
namespace {

// Midpoint subdivision (each triangle into four; positions and texture coordinates), for a dense
// scan of the same shape.
Mesh Subdivide(const Mesh& m) {
  Mesh out = m;
  std::map<std::pair<int, int>, int> mid, mid_uv;
  std::vector<Eigen::RowVector3d> V;
  std::vector<Eigen::RowVector2d> UV;
  for (int i = 0; i < m.V.rows(); ++i) V.push_back(m.V.row(i));
  for (int i = 0; i < m.UV.rows(); ++i) UV.push_back(m.UV.row(i));
  auto split = [](std::map<std::pair<int, int>, int>& memo, auto& list, int a, int b) {
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    auto it = memo.find(key);
    if (it != memo.end()) return it->second;
    list.push_back(0.5 * (list[a] + list[b]));
    return memo[key] = static_cast<int>(list.size()) - 1;
  };
  const bool uv = m.FUV.rows() == m.F.rows() && m.UV.rows() > 0;
  out.F.resize(4 * m.F.rows(), 3);
  if (uv) out.FUV.resize(4 * m.F.rows(), 3);
  out.face_part.resize(4 * m.F.rows());
  for (int f = 0; f < m.F.rows(); ++f) {
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    const int ab = split(mid, V, a, b), bc = split(mid, V, b, c), ca = split(mid, V, c, a);
    const int rows[4][3] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
    for (int k = 0; k < 4; ++k) {
      out.F.row(4 * f + k) << rows[k][0], rows[k][1], rows[k][2];
      out.face_part[4 * f + k] = m.face_part[f];
    }
    if (uv) {
      const int ta = m.FUV(f, 0), tb = m.FUV(f, 1), tc = m.FUV(f, 2);
      const int tab = split(mid_uv, UV, ta, tb), tbc = split(mid_uv, UV, tb, tc),
                tca = split(mid_uv, UV, tc, ta);
      const int t[4][3] = {{ta, tab, tca}, {tab, tb, tbc}, {tca, tbc, tc}, {tab, tbc, tca}};
      for (int k = 0; k < 4; ++k) out.FUV.row(4 * f + k) << t[k][0], t[k][1], t[k][2];
    }
  }
  out.V.resize(V.size(), 3);
  for (size_t i = 0; i < V.size(); ++i) out.V.row(i) = V[i];
  out.UV.resize(UV.size(), 2);
  for (size_t i = 0; i < UV.size(); ++i) out.UV.row(i) = UV[i];
  out.N.resize(0, 3);
  out.C.resize(0, 3);
  return out;
}

struct Timed {
  double read_seconds = 0, median_seconds = 0;
  std::map<std::string, double> stages;
};

// Fits `scan` n times into *r: the median of the fit times, and the stage times of the last fit.
Status TimedFit(const ScanFitter& fitter, const Mesh& scan, int n, ScanHead* r, Timed* timed) {
  std::vector<double> secs;
  const auto fit = [&] { return fitter.Run(scan, r); };
  const Status s = bench::TimeRuns(n, fit, &secs);
  if (!s.ok()) return s;
  timed->median_seconds = bench::Median(secs);
  timed->stages = r->head.seconds;
  return Status::Ok();
}

// The fitted head's accuracy against the scan, and that of the transform the fit produced
// ("direct"), the coarse (DFFD) and fine-fit stages and the generic head, into (*o)["accuracy"];
// the scale into (*o)["mm_per_scan_unit"].
void AccuracyJson(const GenericHead& head, const Mesh& scan, const ScanHead& r, nlohmann::json* o) {
  const std::vector<std::string> marks = {"eye_outer_corner_l", "eye_outer_corner_r",
                                          "nose_tip",           "chin_bottom",
                                          "lip_corner_l",       "lip_corner_r"};
  // head -> scan, exactly the inverse of the fit's scan -> head similarity.
  const Eigen::Matrix4d to_scan = r.scan_to_head.inverse();
  std::vector<Eigen::Vector3d> scan_marks;
  std::vector<int> head_marks;
  for (const auto& m : marks) {
    const int i = head.FindPoint(m);
    head_marks.push_back(i);
    scan_marks.push_back(
        (to_scan * r.head.mesh.V.row(head.points[i].vertex).transpose().homogeneous())
            .hnormalized());
  }
  const double mm_per_unit = 91.0 / (scan_marks[0] - scan_marks[1]).head<2>().norm();
  (*o)["mm_per_scan_unit"] = mm_per_unit;
  AccuracyOptions direct;
  direct.icp_iterations = 0;
  direct.start = to_scan;
  const Eigen::Vector3d nose = scan_marks[2];
  nlohmann::json& a = (*o)["accuracy"];
  a["fitted"] = HeadAccuracy(head, r.head.mesh.V, scan, scan_marks, head_marks, nose, mm_per_unit);
  a["fitted_direct"] =
      HeadAccuracy(head, r.head.mesh.V, scan, scan_marks, head_marks, nose, mm_per_unit, direct);
  a["coarse_dffd"] = HeadAccuracy(head, r.coarse, scan, scan_marks, head_marks, nose, mm_per_unit);
  a["fine_fit"] = HeadAccuracy(head, r.fine, scan, scan_marks, head_marks, nose, mm_per_unit);
  a["generic_head"] =
      HeadAccuracy(head, head.mesh.V, scan, scan_marks, head_marks, nose, mm_per_unit);
}

nlohmann::json FitSummaryJson(const ScanFitSummary& s) {
  return {{"front_depths", s.front_depths},         {"grazing_points", s.grazing_points},
          {"covers_back", s.covers_back},           {"side_points_dropped", s.side_points_dropped},
          {"reliable_points", s.reliable_points},   {"fine_vertices", s.fine_vertices},
          {"refined_vertices", s.refined_vertices}, {"refine_iterations", s.refine_iterations},
          {"refine_rms_mm", s.refine_rms_mm}};
}

// The fit time of the scan subdivided twice (about 142k vertices for the full LPS scan).
Status DenseScanJson(const ScanFitter& fitter, const Mesh& scan, int repeat, nlohmann::json* o) {
  const Mesh dense = Subdivide(Subdivide(scan));
  Timed td;
  ScanHead rd;
  const Status s = TimedFit(fitter, dense, std::max(1, repeat / 2), &rd, &td);
  if (!s.ok()) return s;
  *o = {{"vertices", dense.num_vertices()},
        {"triangles", dense.num_faces()},
        {"speed", {{"fit_seconds_median", td.median_seconds}, {"stage_seconds", td.stages}}}};
  return Status::Ok();
}

int Run(const std::string& data, int repeat, const ScanFitOptions& options) {
  const std::string dir = data + "/scans/lee-perry-smith/";
  GenericHead head;
  Status st = LoadGenericHead(DefaultGenericModelsFolder(), &head);
  if (!st.ok()) return bench::Fail(st, 3);
  const Stopwatch setup_watch;
  std::unique_ptr<ScanFitter> fitter;
  st = ScanFitter::Create(head, options, &fitter);
  if (!st.ok()) return bench::Fail(st, 4);
  nlohmann::json out;
  out["setup_seconds"] = setup_watch.Seconds();
  for (const auto& [k, v] : fitter->pipeline().create_seconds()) out["setup_part_seconds"][k] = v;
  for (const std::string name : {"lps_front_scan", "lps_full_scan"}) {
    Mesh scan;
    const Stopwatch read_watch;
    if (!(st = ReadMesh(dir + name + ".wrl", &scan)).ok())
      return bench::Fail(Status::InputError(st.message() + " (pass --data)"), 3);
    Timed timed;
    timed.read_seconds = read_watch.Seconds();
    ScanHead r;
    if (!(st = TimedFit(*fitter, scan, repeat, &r, &timed)).ok()) return bench::Fail(st, 4, name);
    nlohmann::json& o = out["scans"][name];
    o["vertices"] = scan.num_vertices();
    AccuracyJson(head, scan, r, &o);
    // The texture against the scan's own colours: the head re-rendered unlit with the views'
    // cameras, against the views (photo_bench's protocol).
    if (!(st = TextureFidelity(fitter->renderer(), head, r.head, &o["texture"])).ok())
      return bench::Fail(st, 4, name);
    o["speed"] = {{"read_seconds", timed.read_seconds},
                  {"fit_seconds_median", timed.median_seconds},
                  {"stage_seconds", timed.stages}};
    o["summary"] = FitSummaryJson(r.summary);
    if (name == "lps_full_scan" &&
        !(st = DenseScanJson(*fitter, scan, repeat, &out["scans"]["lps_full_scan_subdivided"]))
             .ok())
      return bench::Fail(st, 4, "dense");
  }
  out["peak_memory_mb"] = PeakMemoryMb();
  return bench::PrintJson(out);
}

}  // namespace
}  // namespace headclone

int main(int argc, char** argv) {
  using namespace headclone;
  UseOneRetainingHeap();  // as the CLI does
  std::string data = bench::DefaultDataFolder();
  int repeat = 5;
  ScanFitOptions options;
  return bench::RunBench(
      argc, argv,
      "Usage: scan_bench [--data DIR] [--repeat N] [--smoothness W] [--rounds N] "
      "[--point-weight W]",
      {bench::TextOption("--data", &data), bench::IntOption("--repeat", &repeat, 1),
       bench::RealOption("--smoothness", &options.refine.smoothness),
       bench::IntOption("--rounds", &options.refine.rounds, 0),
       bench::RealOption("--point-weight", &options.refine.point_weight)},
      [&] { return Run(data, repeat, options); });
}
