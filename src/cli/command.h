#pragma once
// Shared plumbing of the headclone subcommands: global flags, failures and JSON summaries (the
// exit codes are core/status.h's ExitCode). Defined in command.cc; main.cc only parses and
// dispatches.

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "core/status.h"

namespace headclone::cli {

/// CLI::Range for floating-point options that also refuses NaN and infinities (CLI::Range lets
/// NaN through: every comparison with it is false).
CLI::Validator FiniteRange(double min, double max);

/// --blendshapes SET (mpa or arkit: head.glb's morph targets, jobs/head_outputs.h) on `cmd`,
/// bound to `set`.
CLI::Option* AddBlendshapesOption(CLI::App* cmd, std::string* set);

struct GlobalFlags {
  bool json = false;     ///< machine-readable summary on stdout
  bool quiet = false;    ///< only errors on stderr
  bool verbose = false;  ///< debug logging on stderr
};

/// What a subcommand leaves for main() to run after parsing.
struct Context {
  GlobalFlags flags;
  std::function<int()> run;  ///< set by the chosen subcommand's callback
};

/// Reports a failed status on stderr (and as {"ok": false, ...} on stdout with --json) and returns
/// its exit code.
int Fail(const Context& ctx, const Status& status);
/// Prints the summary on stdout when --json is given.
void PrintJson(const Context& ctx, nlohmann::json summary);

void RegisterInfo(CLI::App& app, Context& ctx);
void RegisterConvert(CLI::App& app, Context& ctx);
void RegisterRender(CLI::App& app, Context& ctx);
void RegisterPhotos(CLI::App& app, Context& ctx);
void RegisterDemo(CLI::App& app, Context& ctx);
void RegisterAnimate(CLI::App& app, Context& ctx);
void RegisterView(CLI::App& app, Context& ctx);
void RegisterEdit(CLI::App& app, Context& ctx);
void RegisterScan(CLI::App& app, Context& ctx);
void RegisterBatch(CLI::App& app, Context& ctx);
void RegisterWeb(CLI::App& app, Context& ctx);
/// `completion bash`: walks `app` when it runs, so register it with the others, in any order.
void RegisterCompletion(CLI::App& app, Context& ctx);

}  // namespace headclone::cli
