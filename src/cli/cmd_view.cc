// headclone view HEAD [--fap FILE | --script FILE]: the interactive expression viewer.
#include <spdlog/spdlog.h>

#include "cli/animation_input.h"
#include "cli/command.h"
#include "viewer/viewer.h"

namespace headclone::cli {

namespace {
struct ViewArgs {
  std::string head, fap, script, screenshot;
  int width = 1280, height = 800, frames = 0;
  bool no_vsync = false, paused = false;
};
}  // namespace

void RegisterView(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* cmd = app.add_subcommand(
      "view", "Open a window with the head: orbit, zoom, play a FAP stream or script, MPA sliders");
  cmd->footer(
      "Examples:\n"
      "  headclone view clone/ --fap joy.fap\n"
      "  headclone view generic_models/generic_head.wrl      # sliders only\n\n"
      "Needs a display (under no X server: xvfb-run -a headclone view ...). Mouse drag orbits,\n"
      "the wheel zooms, space plays/pauses, R resets the view, Z zeroes the sliders.\n"
      "--frames N --screenshot F.png renders N frames, saves the last one and exits.");
  cmd->add_option("head", args->head, "Head folder or model file (as for animate)")->required();
  auto* fap = cmd->add_option("--fap", args->fap, "MPEG-4 FAP text stream (.fap)");
  cmd->add_option("--script", args->script, "Timed expression script")->excludes(fap);
  cmd->add_option("--width", args->width, "Window width")->check(CLI::Range(320, 4096));
  cmd->add_option("--height", args->height, "Window height")->check(CLI::Range(240, 4096));
  cmd->add_flag("--paused", args->paused, "Start paused");
  cmd->add_option("--frames", args->frames, "Stop after N frames (scripted runs)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--screenshot", args->screenshot, "Save the last frame (with --frames)");
  cmd->add_flag("--no-vsync", args->no_vsync, "Draw as fast as possible (frame-rate checks)");
  cmd->callback([&ctx, args]() {
    ctx.run = [&ctx, args]() {
      if (!args->screenshot.empty() && args->frames == 0)
        return Fail(ctx, Status::InvalidArgument("--screenshot needs --frames N"));
      AnimationInput in;
      Status s = LoadAnimationInput(args->head, args->fap, args->script, 0, &in);
      if (!s.ok()) return Fail(ctx, s);
      Playback playback;
      playback.clip = in.weights;
      playback.fps = in.fps;
      ViewerOptions o;
      o.width = args->width, o.height = args->height;
      o.max_frames = args->frames;
      o.screenshot = args->screenshot;
      o.start_playing = !args->paused;
      o.vsync = !args->no_vsync;
      ViewerSummary summary;
      if (!(s = RunViewer(in.head, in.rig, playback, o, &summary)).ok()) return Fail(ctx, s);
      spdlog::info("{} frames in {:.2f} s: {:.1f} fps", summary.frames, summary.seconds,
                   summary.fps());
      PrintJson(ctx, {{"frames", summary.frames},
                      {"seconds", summary.seconds},
                      {"fps", summary.fps()},
                      {"screenshot", args->screenshot}});
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace headclone::cli
