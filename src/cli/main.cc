// headclone: two photos or a range scan in, an animatable textured 3D head out.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>

#include "cli/command.h"
#include "core/memory.h"

#ifndef HEADCLONE_VERSION
#define HEADCLONE_VERSION "unknown"
#endif

namespace headclone::cli {
namespace {

// The global flags and the subcommands on `app`, each subcommand's footer naming the global flags.
void AddCommands(CLI::App& app, Context& ctx) {
  app.set_version_flag("--version", std::string("headclone ") + HEADCLONE_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // --json, --quiet, --verbose also work after the subcommand
  app.footer(
      "Exit codes: 0 ok, 1 internal error, 2 bad arguments, 3 unreadable or malformed input,\n"
      "4 processing failure, 5 output not written. See docs/cli.md.");
  app.add_flag("--json", ctx.flags.json, "Print a machine-readable summary on stdout");
  app.add_flag("-q,--quiet", ctx.flags.quiet, "Only report errors on stderr");
  app.add_flag("-v,--verbose", ctx.flags.verbose, "Debug logging on stderr");
  RegisterInfo(app, ctx);
  RegisterConvert(app, ctx);
  RegisterRender(app, ctx);
  RegisterPhotos(app, ctx);
  RegisterDemo(app, ctx);
  RegisterAnimate(app, ctx);
  RegisterView(app, ctx);
  RegisterEdit(app, ctx);
  RegisterScan(app, ctx);
  RegisterBatch(app, ctx);
  RegisterWeb(app, ctx);
  RegisterCompletion(app, ctx);
  for (CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    sub->footer(sub->get_footer() +
                "\n\nGlobal flags, before or after the subcommand: --json (a machine-readable "
                "summary on stdout),\n-q/--quiet (only errors on stderr), -v/--verbose (debug "
                "logging).");
  }
}

// Reports a parse error `e` and returns kExitUsage. The parse stopped before the flags were
// stored: --json is looked for by hand, so that a usage error is a JSON summary too
// (docs/cli.md), and an unknown subcommand is named.
int UsageError(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  bool json = false;
  std::string first;  // the first word that is not an option
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    json = json || a == "--json";
    if (first.empty() && !a.empty() && a[0] != '-') first = a;
  }
  std::string message = e.what();
  if (!first.empty()) {
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      known = known || sub->get_name() == first;
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) message = "unknown subcommand '" + first + "' (subcommands: " + names + ")";
  }
  if (message == e.what()) {
    app.exit(e);
  } else {
    std::cerr << message << "\nRun with --help for more information.\n";
  }
  if (json) {
    std::cout << nlohmann::json{{"ok", false}, {"error", message}, {"exit_code", kExitUsage}}.dump(
                     2)
              << "\n";
  }
  return kExitUsage;
}

}  // namespace
}  // namespace headclone::cli

int main(int argc, char** argv) {
  using namespace headclone;
  using namespace headclone::cli;
  headclone::UseOneRetainingHeap();
  auto logger = spdlog::stderr_color_mt("headclone");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("%^[%l]%$ %v");

  CLI::App app{
      "headclone: clone a person's head from two photos or a range scan into an animatable "
      "textured 3D head (Lee & Magnenat-Thalmann, Fast head modeling for animation, 2000)."};
  Context ctx;
  AddCommands(app, ctx);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    return UsageError(app, e, argc, argv);
  }
  spdlog::set_level(ctx.flags.quiet     ? spdlog::level::err
                    : ctx.flags.verbose ? spdlog::level::debug
                                        : spdlog::level::info);
  if (!ctx.run) return kExitUsage;
  try {
    return ctx.run();
  } catch (const std::exception& e) {
    spdlog::critical("internal error: {}", e.what());
    return kExitInternal;
  }
}
