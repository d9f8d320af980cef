// io_render_bench: how long the foundation's stages take on this machine, as JSON on stdout.
// Reads the generic head and (when ../shared/data is present) the LPS scans, writes .glb and
// .wrl, and renders 1024x1024 frames. Each figure is the median of several runs.
//
// Usage: io_render_bench [--repeat N]

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_common.h"
#include "core/generic_head.h"
#include "core/mesh_io.h"
#include "render/offscreen_renderer.h"

namespace headclone {
namespace {
namespace fs = std::filesystem;

double MedianMs(int repeat, const std::function<void()>& f) {
  return 1e3 * bench::Median(bench::TimeRuns(repeat, f));
}

int Run(int repeat) {
  nlohmann::json out;
  out["repeat"] = repeat;
  std::vector<std::pair<std::string, std::string>> inputs = {
      {"generic_head", (fs::path(DefaultGenericModelsFolder()) / kGenericMeshFile).string()}};
  const fs::path data = fs::path(bench::DefaultDataFolder()) / "scans" / "lee-perry-smith";
  if (fs::exists(data)) {
    inputs.emplace_back("lps_front_scan", (data / "lps_front_scan.wrl").string());
    inputs.emplace_back("lps_full_scan", (data / "lps_full_scan.wrl").string());
  }
  std::unique_ptr<OffscreenRenderer> renderer;
  const Stopwatch create;
  Status s = OffscreenRenderer::Create(&renderer);
  out["renderer_create_ms"] = 1e3 * create.Seconds();
  if (!s.ok()) return bench::Fail(s, 4);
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
  return bench::PrintJson(out);
}

}  // namespace
}  // namespace headclone

int main(int argc, char** argv) {
  using namespace headclone;
  int repeat = 5;
  return bench::RunBench(argc, argv, "Usage: io_render_bench [--repeat N]",
                         {bench::IntOption("--repeat", &repeat, 1)}, [&] { return Run(repeat); });
}
