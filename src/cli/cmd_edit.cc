// headclone edit --front F [--side S] [--features FILE] --out DIR: the operator editor.
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>

#include "cli/command.h"
#include "editor/editor_window.h"
#include "editor/edits_file.h"
#include "jobs/head_outputs.h"
#include "viewer/editor_gui.h"

namespace headclone::cli {

namespace {
struct EditArgs {
  std::string front, side, out, features, edits, script, screenshot;
  int width = 1600, height = 720, frames = 0;
  bool no_vsync = false;
  PhotoPipelineOptions pipeline;
  HeadOutputOptions output;
};

// The editor on the photos of `args` (and the features to start from): reads them, opens the
// window, saves through WriteHeadOutputs, prints the window's summary.
int RunEdit(const Context& ctx, const std::shared_ptr<const EditArgs>& args) {
  if (!args->screenshot.empty() && args->frames == 0)
    return Fail(ctx, Status::InvalidArgument("--screenshot needs --frames N"));
  EditorWindowOptions o;
  Status s;
  if (!args->script.empty() && !(s = ReadEditorScript(args->script, &o.script)).ok())
    return Fail(ctx, s);
  GenericHead head;
  if (!(s = LoadGenericHead(DefaultGenericModelsFolder(), &head)).ok()) return Fail(ctx, s);
  Image front, side;
  if (!(s = ReadImage(args->front, &front)).ok()) return Fail(ctx, s);
  if (!args->side.empty() && !(s = ReadImage(args->side, &side)).ok()) return Fail(ctx, s);
  DetectedFeatures given;
  if (!args->features.empty() && !(s = ReadFeaturesJson(args->features, head, &given)).ok())
    return Fail(ctx, s);
  SurfaceEdits edits;
  if (!args->edits.empty() && !(s = ReadEditsJson(args->edits, &edits)).ok()) return Fail(ctx, s);
  // Before the models load (two seconds): a missing display is said at once.
  if (!EditorDisplayAvailable())
    return Fail(ctx, Status::ProcessingError(
                         "no display for the editor window (run under X, or xvfb-run -a)"));
  std::unique_ptr<PhotoPipeline> pipeline;
  if (!(s = PhotoPipeline::Create(head, args->pipeline, &pipeline)).ok()) return Fail(ctx, s);
  std::unique_ptr<EditSession> session;
  PhotoInput failed = PhotoInput::kFront;
  s = EditSession::Create(*pipeline, front, side, args->features.empty() ? nullptr : &given,
                          EditorOptions(), &session, &failed, &edits);
  if (!s.ok()) {
    const std::string& which = failed == PhotoInput::kSide ? args->side : args->front;
    return Fail(ctx, Status(s.code(), which + ": " + s.message()));
  }
  o.width = args->width, o.height = args->height;
  o.max_frames = args->frames;
  o.screenshot = args->screenshot;
  o.vsync = !args->no_vsync;
  o.save = [&head, args](const PhotoHead& result, const EditState& state, std::string* message) {
    // On the window's save thread: a renderer (EGL context) of its own for the previews.
    std::unique_ptr<OffscreenRenderer> renderer;
    Status st = OffscreenRenderer::Create(&renderer);
    if (!st.ok()) return st;
    nlohmann::json report;
    st =
        WriteHeadOutputs(args->out, head, result, renderer.get(), args->output,
                         {{"front", args->front}, {"side", args->side}, {"edited", true}}, &report);
    // The surface edits beside features.json, for `photos --edits` and `edit --edits`.
    if (st.ok()) st = WriteEditsJson(args->out + "/edits.json", state.edits);
    if (st.ok())
      *message = "saved " + args->out + " (" +
                 fmt::format("{}", fmt::join(kHeadOutputFiles, ", ")) + ", edits.json)";
    return st;
  };
  EditorSummary summary;
  if (!(s = RunEditor(session.get(), o, &summary)).ok()) return Fail(ctx, s);
  for (const auto& m : summary.messages) spdlog::info("{}", m);
  std::vector<double> u = summary.update_seconds;
  std::sort(u.begin(), u.end());
  const double median = u.empty() ? 0 : u[u.size() / 2], worst = u.empty() ? 0 : u.back();
  spdlog::info("{} frames, {} edits, {} saves; head updates: median {:.0f} ms, worst {:.0f} ms",
               summary.frames, summary.edits, summary.saves, 1000 * median, 1000 * worst);
  PrintJson(ctx, {{"frames", summary.frames},
                  {"seconds", summary.seconds},
                  {"edits", summary.edits},
                  {"saves", summary.saves},
                  {"update_seconds", summary.update_seconds},
                  {"update_seconds_median", median},
                  {"messages", summary.messages},
                  {"out", args->out}});
  if (!summary.last_save.ok()) return Fail(ctx, summary.last_save);
  return static_cast<int>(kExitOk);
}

}  // namespace

void RegisterEdit(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<EditArgs>();
  CLI::App* cmd = app.add_subcommand(
      "edit",
      "Correct the detected features by hand, with the head updated live; save writes "
      "the outputs of `photos`");
  cmd->footer(
      "Example:\n  headclone edit --front front.jpg --side side.jpg --out clone/\n\n"
      "Needs a display (under no X server: xvfb-run -a headclone edit ...). Drag a point to move\n"
      "it (it becomes yours, pinned); draw over a contour to replace the stretch between the\n"
      "stroke's ends; right click or A pins and unpins; R reruns the selected contour's snakes;\n"
      "E switches to the relief tool: drag round an area, then draw in it to push it in (I) or\n"
      "pull it out (O; J and K change the height); Space starts a new region. G switches to the\n"
      "inflation tool: drag round the hair and the head's outline follows the silhouette; P then\n"
      "a stroke draws its profile curve, L a region of it that the next curve shapes.\n"
      "Ctrl+Z / Ctrl+Y undo and redo; Ctrl+S saves into --out the files `headclone photos`\n"
      "writes (features.json included, for `photos --features`) and edits.json (the inflations\n"
      "and reliefs, for `photos --edits`). H shows every shortcut.\n"
      "--script F.json plays recorded input events (docs/editor.md); with --frames N the run\n"
      "stops after N frames and --screenshot saves the last one.");
  cmd->add_option("--front", args->front, "Front photo (JPEG, PNG, TIFF)")->required();
  cmd->add_option("--side", args->side, "Profile photo, either side");
  cmd->add_option("--out", args->out, "Output folder written on save")->required();
  cmd->add_option("--features", args->features,
                  "Start from a features.json (a previous save, or `photos` output)");
  cmd->add_option("--edits", args->edits,
                  "Start from the surface edits of an edits.json (a previous save)");
  cmd->add_option("--texture-size", args->pipeline.texture.size,
                  "Width and height of the saved texture.jpg in pixels")
      ->check(CLI::Range(256, 8192))
      ->capture_default_str();
  cmd->add_option("--texture-quality", args->output.jpeg_quality, "JPEG quality of texture.jpg")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--width", args->width, "Window width")->check(CLI::Range(640, 8192));
  cmd->add_option("--height", args->height, "Window height")->check(CLI::Range(360, 8192));
  cmd->add_option("--script", args->script, "Recorded input events to play (JSON)");
  cmd->add_option("--frames", args->frames, "Stop after N frames (scripted runs)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--screenshot", args->screenshot, "Save the last frame (with --frames)");
  cmd->add_flag("--no-vsync", args->no_vsync, "Draw as fast as possible");
  cmd->callback([&ctx, args]() { ctx.run = [&ctx, args]() { return RunEdit(ctx, args); }; });
}

}  // namespace headclone::cli
