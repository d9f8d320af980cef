// headclone web HEAD --out DIR: the head as a self-contained web page (jobs/web_page.h).
#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "jobs/web_page.h"

namespace headclone::cli {

namespace {
struct WebArgs {
  std::string head, out;
};
}  // namespace

void RegisterWeb(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<WebArgs>();
  CLI::App* cmd = app.add_subcommand(
      "web", "Write a web page that shows a head: orbit, a slider per morph target, its clips");
  cmd->footer(
      "Example:\n  headclone web clone/ --out clone_web/\n"
      "  headclone web joy/animation.glb --out joy_web/\n"
      "  python3 -m http.server -d clone_web/ 8000   # then open http://127.0.0.1:8000/\n\n"
      "HEAD is a .glb, or a folder with animation.glb (animate's output: the head and its clip)\n"
      "or head.glb (photos, demo, scan). DIR gets index.html, its scripts, the glb as head.glb\n"
      "and three.js (from web/node_modules, no CDN). Browsers load no modules from file://:\n"
      "serve DIR with any http server. docs/web.md.");
  cmd->add_option("head", args->head, "A .glb or a head folder")->required();
  cmd->add_option("--out", args->out, "The page's folder")->required();
  cmd->callback([&ctx, args]() {
    ctx.run = [&ctx, args]() {
      std::string glb;
      Status s = FindHeadGlb(args->head, &glb);
      WebPageSummary summary;
      if (s.ok()) s = WriteWebPage(glb, args->out, WebPageOptions{}, &summary);
      if (!s.ok()) return Fail(ctx, s);
      spdlog::info("wrote the page of {} into {} ({} morph targets; clips: {})", glb, args->out,
                   summary.morph_targets.size(), summary.clips.size());
      spdlog::info("serve it: python3 -m http.server -d {} 8000, then open http://127.0.0.1:8000/",
                   args->out);
      PrintJson(ctx, {{"input", args->head},
                      {"glb", glb},
                      {"output", args->out},
                      {"morph_targets", summary.morph_targets},
                      {"clips", summary.clips},
                      {"files", summary.files}});
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace headclone::cli
