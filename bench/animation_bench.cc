// animation_bench: per-frame cost of expression playback on a full head, as JSON on stdout.
//
// For every Xface FAP stream in ../shared/data/animation/xface: the FAP -> MPA mapping of one
// frame plus the deformation of the whole head (MpaRig::Evaluate on all 4,844 vertices), timed
// over every frame, repeated; and the offscreen render of one textured frame at 512 x 512.
//
// Usage: animation_bench [--data DIR] [--repeat N]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "animation/fap_mapper.h"
#include "animation/mpa_rig.h"
#include "bench_args.h"
#include "render/offscreen_renderer.h"

namespace headclone {
namespace {

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * (v.size() - 1))];
}

int Run(const std::string& data, int repeat) {
  GenericHead head;
  Status s = LoadGenericHead(DefaultGenericModelsFolder(), &head);
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 3;
  }
  const auto t0 = std::chrono::steady_clock::now();
  MpaRig rig;
  FapMapper mapper;
  s = MpaRig::Create(head, head.mesh, &rig);
  if (s.ok()) s = FapMapper::Create(head, &mapper);
  const double setup_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 4;
  }
  nlohmann::json out;
  out["head_vertices"] = head.mesh.num_vertices();
  out["mpas"] = rig.num_mpas();
  out["setup_ms"] = setup_ms;
  std::vector<double> all;
  Eigen::MatrixXd V;
  Eigen::VectorXd w;
  const std::string dir = data + "/animation/xface";
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".fap") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) {
    FapStream stream;
    if (!(s = ReadFapStream(f, &stream)).ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 3;
    }
    std::vector<double> us;
    for (int r = 0; r < repeat; ++r) {
      for (int i = 0; i < stream.num_frames(); ++i) {
        const auto a = std::chrono::steady_clock::now();
        mapper.Intensities(stream, i, &w);
        rig.Evaluate(w, &V);
        us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - a)
                         .count());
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
      const auto a = std::chrono::steady_clock::now();
      rig.Evaluate(Eigen::VectorXd::Constant(rig.num_mpas(), 0.1 * i), &m.V);
      m.N.resize(0, 3);
      renderer->Render(m, cam, RenderOptions(), &rr);
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
    }
    out["render_512_ms_median"] = Percentile(ms, 0.5);
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace
}  // namespace headclone

int main(int argc, char** argv) {
  std::string data = std::string(HEADCLONE_SOURCE_DIR) + "/../shared/data";
  int repeat = 20;
  using namespace headclone::bench;
  int exit_code = 0;
  if (!ParseBenchArgs(argc, argv, "Usage: animation_bench [--data DIR] [--repeat N]",
                      {TextOption("--data", &data), IntOption("--repeat", &repeat, 1)}, &exit_code))
    return exit_code;
  return headclone::Run(data, repeat);
}
