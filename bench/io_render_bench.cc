// io_render_bench: how long the foundation's stages take on this machine, as JSON on stdout.
// Reads the generic head and (when ../shared/data is present) the LPS scans, writes .glb and
// .wrl, and renders 1024x1024 frames. Each figure is the median of several runs.
//
// Usage: io_render_bench [--repeat N]

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_args.h"
#include "core/generic_head.h"
#include "core/mesh_io.h"
#include "render/offscreen_renderer.h"

namespace headclone {
namespace {
namespace fs = std::filesystem;

double MedianMs(int repeat, const std::function<void()>& f) {
  std::vector<double> t;
  for (int i = 0; i < repeat; ++i) {
    const auto a = std::chrono::steady_clock::now();
    f();
    t.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

int Run(int repeat) {
  nlohmann::json out;
  out["repeat"] = repeat;
  std::vector<std::pair<std::string, std::string>> inputs = {
      {"generic_head", (fs::path(DefaultGenericModelsFolder()) / kGenericMeshFile).string()}};
  const fs::path data =
      fs::path(HEADCLONE_SOURCE_DIR) / ".." / "shared" / "data" / "scans" / "lee-perry-smith";
  if (fs::exists(data)) {
    inputs.emplace_back("lps_front_scan", (data / "lps_front_scan.wrl").string());
    inputs.emplace_back("lps_full_scan", (data / "lps_full_scan.wrl").string());
  }
  std::unique_ptr<OffscreenRenderer> renderer;
  const auto t0 = std::chrono::steady_clock::now();
  Status s = OffscreenRenderer::Create(&renderer);
  out["renderer_create_ms"] =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 4;
  }
  out["renderer"] = renderer->RendererName();
  const fs::path tmp =
      fs::temp_directory_path() / ("headclone_bench_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  for (const auto& [name, path] : inputs) {
    Mesh mesh;
    nlohmann::json j;
    j["read_ms"] = MedianMs(repeat, [&] { ThrowIfError(ReadMesh(path, &mesh)); });
    j["vertices"] = mesh.num_vertices();
    j["triangles"] = mesh.num_faces();
    j["write_glb_ms"] =
        MedianMs(repeat, [&] { ThrowIfError(WriteMesh((tmp / "m.glb").string(), mesh)); });
    j["read_glb_ms"] = MedianMs(repeat, [&] {
      Mesh back;
      ThrowIfError(ReadMesh((tmp / "m.glb").string(), &back));
    });
    j["write_wrl_ms"] =
        MedianMs(repeat, [&] { ThrowIfError(WriteMesh((tmp / "m.wrl").string(), mesh)); });
    const Camera cam = FrameBox(ComputeBoundingBox(mesh.V), View::kThreeQuarter, 1024, 1024);
    RenderResult r;
    j["render_1024_ms"] =
        MedianMs(repeat, [&] { ThrowIfError(renderer->Render(mesh, cam, RenderOptions(), &r)); });
    out["inputs"][name] = j;
  }
  fs::remove_all(tmp);
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace
}  // namespace headclone

int main(int argc, char** argv) {
  int repeat = 5;
  int exit_code = 0;
  if (!headclone::bench::ParseBenchArgs(argc, argv, "Usage: io_render_bench [--repeat N]",
                                        {headclone::bench::IntOption("--repeat", &repeat, 1)},
                                        &exit_code))
    return exit_code;
  try {
    return headclone::Run(repeat);
  } catch (const headclone::StatusError& e) {
    std::fprintf(stderr, "%s\n", e.status.message().c_str());
    return 3;
  }
}
