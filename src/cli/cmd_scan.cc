// headclone scan SCAN --out DIR: one range scan -> an animatable head of the generic topology
// (jobs/scan_job.h); this file parses the flags and prints.
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "cli/scan_flags.h"
#include "jobs/scan_job.h"

namespace headclone::cli {

namespace {
struct ScanArgs {
  std::string input, out;
  ScanFitOptions fit;
  HeadOutputOptions output;
  bool no_fine = false, no_refine = false;
};
}  // namespace

void AddScanFitOptions(CLI::App* cmd, ScanFitOptions* fit, HeadOutputOptions* output, bool* no_fine,
                       bool* no_refine) {
  cmd->add_option("--texture-size", fit->pipeline.texture.size,
                  "Width and height of texture.jpg in pixels")
      ->check(CLI::Range(256, 8192))
      ->capture_default_str();
  cmd->add_option("--texture-quality", output->jpeg_quality, "JPEG quality of texture.jpg")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  AddBlendshapesOption(cmd, &output->blendshapes);
  cmd->add_option("--render-size", fit->views.render_size,
                  "Pixels of the front and side views the features are found on")
      ->check(CLI::Range(256, 4096))
      ->capture_default_str();
  cmd->add_option("--depth-neighbours", fit->depths.neighbours,
                  "n of the inverse-squared-distance depth rule")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_flag("--no-fine-fit", *no_fine, "Skip the paper's fine fit (coarse DFFD only)");
  cmd->add_flag("--no-refine", *no_refine,
                "Skip the surface refinement (a conjugate-gradient solve) after the fine fit");
}

void RegisterScan(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<ScanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "scan", "Make an animatable head of the generic topology from a range scan");
  cmd->footer(
      "Example:\n  headclone scan ../shared/data/scans/lee-perry-smith/lps_front_scan.wrl "
      "--out lps/\n\n"
      "SCAN is .wrl, .iv, .obj, .glb or .ply (textured, vertex-coloured or plain; partial or "
      "full;\n"
      "any units; reoriented when it is not y-up facing +z). Writes the same files as\n"
      "`headclone photos` (head.glb with MPA morph targets, head.wrl/.iv/.obj, texture.jpg,\n"
      "features.json, report.json, preview.png); report.json adds the scan-to-head transform\n"
      "and the fine-fit and refinement figures. See docs/range_scans.md.");
  cmd->add_option("SCAN", args->input, "Range scan")->required();
  cmd->add_option("--out", args->out, "Output folder")->required();
  AddScanFitOptions(cmd, &args->fit, &args->output, &args->no_fine, &args->no_refine);
  cmd->callback([&ctx, args]() {
    ctx.run = [&ctx, args]() {
      ScanJobOptions o;
      o.fit = args->fit;
      o.output = args->output;
      o.fit.fine.enabled = !args->no_fine;
      o.fit.refine.enabled = !args->no_refine;
      ScanJobSummary jr;
      if (Status s = RunScanJob(args->input, args->out, o, &jr); !s.ok()) return Fail(ctx, s);
      for (const auto& w : jr.warnings) spdlog::warn("{}", w);
      spdlog::info("wrote {} ({})", args->out, fmt::join(kHeadOutputFiles, ", "));
      PrintJson(ctx, jr.report);
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace headclone::cli
