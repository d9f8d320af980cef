// animation_bench: per-frame cost of expression playback on a full head, as JSON on stdout.
//
// For every Xface FAP stream in ../shared/data/animation/xface: the FAP -> MPA mapping of one
// frame plus the deformation of the whole head (MpaRig::Evaluate on all 4,844 vertices), timed
// over every frame, repeated; and the offscreen render of one textured frame at 512 x 512.
//
// Usage: animation_bench [--data DIR] [--repeat N]

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "animation/fap_mapper.h"
#include "animation/mpa_rig.h"
#include "bench_common.h"
#include "render/offscreen_renderer.h"

namespace headclone {
namespace {

using bench::Percentile;

int Run(const std::string& data, int repeat) {
  GenericHead head;
  Status s = LoadGenericHead(DefaultGenericModelsFolder(), &head);
  if (!s.ok()) return bench::Fail(s, 3);
  const Stopwatch setup_watch;
  MpaRig rig;
  FapMapper mapper;
  s = MpaRig::Create(head, head.mesh, &rig);
  if (s.ok()) s = FapMapper::Create(head, &mapper);
  const double setup_ms = 1e3 * setup_watch.Seconds();
  if (!s.ok()) return bench::Fail(s, 4);
  nlohmann::json out;
  out["head_vertices"] = head.mesh.num_vertices();
  out["mpas"] = rig.num_mpas();
  out["setup_ms"] = setup_ms;
  std::vector<double> all;
  Eigen::MatrixXd V;
  Eigen::VectorXd w;
  const std::string dir = data + "/animation/xface";
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".fap") files.push_back(e.path().string());
  if (ec) return bench::Fail(Status::InputError(dir + ": " + ec.message() + " (pass --data)"), 3);
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) {
    FapStream stream;
    if (!(s = ReadFapStream(f, &stream)).ok()) return bench::Fail(s, 3);
    std::vector<double> us;
    for (int r = 0; r < repeat; ++r) {
      for (int i = 0; i < stream.num_frames(); ++i) {
        us.push_back(1e6 * bench::TimeRun([&] {
                       mapper.Intensities(stream, i, &w);
                       rig.Evaluate(w, &V);
                     }));
      }
    }
    all.insert(all.end(), us.begin(), us.end());
    out["streams"][std::filesystem::path(f).stem().string()] = {
        {"frames", stream.num_frames()},
        {"median_us_per_frame", Percentile(us, 0.5)},
        {"p99_us_per_frame", Percentile(us, 0.99)}};
  }
  if (all.empty()) {
    std::fprintf(stderr, "%s: no .fap files (pass --data)\n", dir.c_str());
    return 3;
  }
  out["median_us_per_frame"] = Percentile(all, 0.5);
  out["p99_us_per_frame"] = Percentile(all, 0.99);

  // One rendered frame (what `headclone animate` adds per frame, before the PNG encode).
  std::unique_ptr<OffscreenRenderer> renderer;
  if ((s = OffscreenRenderer::Create(&renderer)).ok()) {
    Mesh m = head.mesh;
    const Camera cam = FrameBox(ComputeBoundingBox(m.V), View::kFront, 512, 512, 1.1);
    std::vector<double> ms;
    RenderResult rr;
    for (int i = 0; i < 10; ++i) {
      ms.push_back(1e3 * bench::TimeRun([&] {
                     rig.Evaluate(Eigen::VectorXd::Constant(rig.num_mpas(), 0.1 * i), &m.V);
                     m.N.resize(0, 3);
                     renderer->Render(m, cam, RenderOptions(), &rr);
                   }));
    }
    out["render_512_ms_median"] = Percentile(ms, 0.5);
  }
  return bench::PrintJson(out);
}

}  // namespace
}  // namespace headclone

int main(int argc, char** argv) {
  using namespace headclone::bench;
  std::string data = DefaultDataFolder();
  int repeat = 20;
  return RunBench(argc, argv, "Usage: animation_bench [--data DIR] [--repeat N]",
                  {TextOption("--data", &data), IntOption("--repeat", &repeat, 1)},
                  [&] { return headclone::Run(data, repeat); });
}
