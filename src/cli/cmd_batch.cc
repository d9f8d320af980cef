// headclone batch INPUTS... --out DIR: many range scans, one output folder each, in parallel,
// resumable and shardable; headclone batch --merge DIR: the shards' reports combined. The batch
// itself is jobs/scan_batch.h, the shard of a scheduler's task jobs/batch_shard.h, the merge
// jobs/batch_merge.h; this file parses the flags and prints the progress and the tables.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

#include "cli/command.h"
#include "cli/scan_flags.h"
#include "jobs/batch_merge.h"
#include "jobs/batch_shard.h"
#include "jobs/scan_batch.h"

namespace headclone::cli {

namespace {

namespace fs = std::filesystem;

struct BatchArgs {
  ScanBatchOptions batch;
  std::string shard;
  int shard_count = 0;  // --shard-count, with --shard auto
  std::string merge;    // --merge DIR
  bool no_fine = false, no_refine = false;
  BatchArgs() {
    batch.jobs = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 64);
  }
};

// SIGINT or SIGTERM (Ctrl-C, a scheduler's time limit or scancel) stops the batch between
// scans: the scans being converted finish, the rest stay pending in batch.json, and the exit
// code is 128 + the signal. The handler is reset by its first signal: a second one ends the
// process at once.
std::atomic<int> g_stop_signal{0};

void OnStopSignal(int signal) { g_stop_signal = signal; }

void CatchStopSignals() {
  struct sigaction action = {};
  action.sa_handler = OnStopSignal;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool ParseShard(const std::string& s, int* index, int* count) {
  const auto slash = s.find('/');
  if (slash == std::string::npos) return false;
  try {
    size_t a = 0, b = 0;
    *index = std::stoi(s.substr(0, slash), &a);
    *count = std::stoi(s.substr(slash + 1), &b);
    if (a != slash || b != s.size() - slash - 1) return false;
  } catch (const std::exception&) {
    return false;
  }
  return *count >= 1 && *index >= 0 && *index < *count;
}

std::string Clock(double seconds) {
  const int s = static_cast<int>(std::lround(seconds));
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

class Progress {
 public:
  // On a terminal the bar is drawn at once, before the first scan is done.
  Progress(int total, bool quiet) : total_(total), quiet_(quiet), tty_(isatty(STDERR_FILENO)) {
    start_ = std::chrono::steady_clock::now();
    if (tty_ && !quiet_ && total_ > 0) {
      Bar(0, 0);
      std::fflush(stderr);
    }
  }
  void Done(const BatchItem& it) {
    std::lock_guard<std::mutex> lock(mu_);
    ++done_;
    if (quiet_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = done_ ? elapsed / done_ * (total_ - done_) : 0;
    const std::string what =
        it.status == BatchItemStatus::kFailed
            ? "failed: " + it.error
            : fmt::format("{} ({:.1f} s)", BatchItemStatusName(it.status), it.seconds);
    if (tty_) {
      std::fprintf(stderr, "\r\033[K%s\n", fmt::format("{}: {}", it.name, what).c_str());
      Bar(elapsed, eta);
      if (done_ == total_) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "[%d/%d] %s: %s  (ETA %s)\n", done_, total_, it.name.c_str(),
                   what.c_str(), Clock(eta).c_str());
    }
    std::fflush(stderr);
  }

 private:
  void Bar(double elapsed, double eta) const {
    const int width = 30, fill = total_ ? width * done_ / total_ : width;
    std::fprintf(stderr, "[%s%s] %d/%d  elapsed %s  ETA %s", std::string(fill, '#').c_str(),
                 std::string(width - fill, '.').c_str(), done_, total_, Clock(elapsed).c_str(),
                 done_ ? Clock(eta).c_str() : "-");
  }

  int total_, done_ = 0;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mu_;
};

// The shard: I/N as given, or from the scheduler's environment (--shard auto).
Status ResolveShard(const Context& ctx, const BatchArgs& args, ScanBatchOptions* o) {
  if (args.shard == "auto") {
    AutoShardOptions from;
    from.count = args.shard_count;
    ShardChoice choice;
    if (Status s = ShardFromEnvironment(from, &choice); !s.ok()) return s;
    o->shard = choice.shard, o->shards = choice.shards;
    if (!ctx.flags.quiet)
      spdlog::info("shard {}/{} (from {})", choice.shard, choice.shards, choice.source);
    return Status::Ok();
  }
  if (args.shard_count != 0) return Status::InvalidArgument("--shard-count goes with --shard auto");
  if (!args.shard.empty() && !ParseShard(args.shard, &o->shard, &o->shards))
    return Status::InvalidArgument("--shard must be I/N with 0 <= I < N, or auto, got '" +
                                   args.shard + "'");
  return Status::Ok();
}

void PrintTable(const ScanBatchSummary& summary) {
  size_t w = 5;
  for (const auto& it : summary.items) w = std::max(w, it.name.size());
  std::cout << fmt::format("{:<{}}  {:<8}  {:>8}  {}\n", "input", w, "status", "seconds", "error");
  for (const auto& it : summary.items)
    std::cout << fmt::format("{:<{}}  {:<8}  {:>8.2f}  {}\n", it.name, w,
                             BatchItemStatusName(it.status), it.seconds, it.error);
  std::cout << fmt::format(
      "{} converted, {} failed, {} skipped{} in {:.1f} s; {}\n", summary.converted, summary.failed,
      summary.skipped,
      summary.pending ? fmt::format(", {} pending", summary.pending) : std::string(),
      summary.seconds, summary.report_path);
}

int RunBatch(const Context& ctx, const BatchArgs& args) {
  ScanBatchOptions o = args.batch;
  if (Status s = ResolveShard(ctx, args, &o); !s.ok()) return Fail(ctx, s);
  o.job.fit.fine.enabled = !args.no_fine;
  o.job.fit.refine.enabled = !args.no_refine;
  std::unique_ptr<Progress> progress;
  ScanBatchCallbacks callbacks;
  // ScanFitter::Create takes seconds before the first scan starts: said on a terminal.
  bool preparing = !ctx.flags.quiet && isatty(STDERR_FILENO);
  if (preparing) {
    std::fprintf(stderr, "reading the generic head and preparing the scan fitter ...");
    std::fflush(stderr);
  }
  const auto prepared = [&preparing]() {
    if (preparing) std::fprintf(stderr, "\r\033[K");
    preparing = false;
  };
  callbacks.started = [&](const std::vector<BatchItem>& items) {
    prepared();
    int skipped = 0, todo = 0;
    for (const BatchItem& it : items) {
      if (it.status == BatchItemStatus::kFailed) spdlog::error("{}", it.error);
      skipped += it.status == BatchItemStatus::kSkipped;
      todo += it.status == BatchItemStatus::kPending;
    }
    if (!ctx.flags.quiet && skipped)
      spdlog::info("{} of {} inputs already converted (--resume)", skipped, items.size());
    progress = std::make_unique<Progress>(todo, ctx.flags.quiet);
  };
  callbacks.progress = [&](const BatchItem& it, int, int) { progress->Done(it); };
  callbacks.cancelled = []() { return g_stop_signal.load() != 0; };
  CatchStopSignals();
  ScanBatchSummary summary;
  const Status run = RunScanBatch(o, callbacks, &summary);
  prepared();  // when it failed before it started
  if (!run.ok()) return Fail(ctx, run);
  for (const auto& w : summary.warnings) spdlog::warn("{}", w);
  if (summary.cancelled)
    spdlog::warn(
        "stopped by signal {}: {} input(s) not started are pending in {} (--resume "
        "converts them)",
        g_stop_signal.load(), summary.pending, summary.report_path);
  if (ctx.flags.json) {
    std::cout << summary.ToJson(o).dump(2) << "\n";  // "ok": no input failed or stayed pending
  } else if (!ctx.flags.quiet) {
    PrintTable(summary);
  }
  if (summary.cancelled) return 128 + g_stop_signal.load();
  return summary.WorstExitCode();
}

// --merge DIR: the shards' reports into DIR/batch.json, the inputs to redo listed.
int RunMerge(const Context& ctx, const std::string& out) {
  BatchMergeOptions o;
  o.out = out;
  BatchMergeSummary m;
  if (Status s = MergeBatchShards(o, &m); !s.ok()) return Fail(ctx, s);
  for (const auto& it : m.report["items"])
    if (it["status"] == "failed") spdlog::error("{}", it["error"].get<std::string>());
  if (ctx.flags.json) {
    std::cout << m.report.dump(2) << "\n";
  } else if (!ctx.flags.quiet) {
    std::cout << fmt::format(
        "{} shards, {} inputs: {} converted, {} failed, {} skipped, {} "
        "pending; {}\n",
        m.shards, m.inputs, m.converted, m.failed, m.skipped, m.pending, m.report_path);
    if (!m.rerun.empty()) {
      std::cout << fmt::format(
          "{} input(s) to redo, listed in {}: run shard(s) {} again with "
          "--resume (sbatch --array={})\n",
          m.rerun.size(), m.rerun_path, fmt::join(m.rerun_shards, ", "),
          fmt::join(m.rerun_shards, ","));
    }
  }
  return m.ExitCode();
}

}  // namespace

void RegisterBatch(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<BatchArgs>();
  ScanBatchOptions& b = args->batch;
  CLI::App* cmd = app.add_subcommand(
      "batch", "Convert many range scans into animatable heads, one output folder each");
  cmd->footer(
      "Examples:\n"
      "  headclone batch scans/ --out heads/ -j 2\n"
      "  headclone batch a.wrl b.obj c.glb --out heads/ --resume\n"
      "  headclone batch scans/ --out heads/ --resume --shard auto    (in a Slurm array task)\n"
      "  headclone batch --merge heads/\n\n"
      "Each input becomes DIR/<stem>/ with the files of `headclone scan`; a folder appears only\n"
      "when complete. A scan that cannot be read or fitted is reported and the rest go on.\n"
      "DIR/batch.json (batch-shard-I-of-N.json with --shard) lists every input's status,\n"
      "error and timings. Exit code 0 when every input converted, else the highest exit code\n"
      "among the failures. --merge DIR combines the shards' reports into DIR/batch.json and\n"
      "lists the inputs to redo in DIR/batch-rerun.txt. See docs/range_scans.md.");
  CLI::Option* inputs = cmd->add_option("INPUTS", b.inputs,
                                        "Scan files, or folders of them (.wrl .iv .obj .glb .ply)");
  CLI::Option* out = cmd->add_option("--out", b.out, "Output folder");
  cmd->add_option(
         "-j,--jobs", b.jobs,
         "Scans converted at once; the batch keeps to this many cores (the default: one per "
         "core, at most 64)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_flag("--resume", b.resume,
                "Skip inputs whose output folder is complete (partial ones are redone)");
  cmd->add_option("--shard", args->shard,
                  "I/N: convert only the inputs whose position modulo N is I (0-based); auto: I "
                  "and N from a Slurm array task (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT) or "
                  "a Kubernetes Indexed Job (JOB_COMPLETION_INDEX, with --shard-count)");
  cmd->add_option("--shard-count", args->shard_count,
                  "With --shard auto: the number of shards (needed for Kubernetes, and for Slurm "
                  "tasks resubmitted alone)")
      ->check(CLI::Range(1, 1 << 20));
  AddScanFitOptions(cmd, &b.job.fit, &b.job.output, &args->no_fine, &args->no_refine);
  CLI::Option* merge = cmd->add_option(
      "--merge", args->merge,
      "Combine the shard reports in this folder (batch-shard-*.json) into its batch.json; no "
      "other option of batch goes with it");
  cmd->callback([&ctx, args, cmd, merge, inputs, out]() {
    if (!args->merge.empty()) {
      for (const CLI::Option* other : cmd->get_options())
        if (other != merge && other != cmd->get_help_ptr() && other->count() > 0)
          throw CLI::ExcludesError(merge->get_name(), other->get_name());
      ctx.run = [&ctx, args]() { return RunMerge(ctx, args->merge); };
      return;
    }
    // Required unless --merge is given, with CLI11's own message.
    if (inputs->count() == 0) throw CLI::RequiredError(inputs->get_name());
    if (out->count() == 0) throw CLI::RequiredError(out->get_name());
    ctx.run = [&ctx, args]() { return RunBatch(ctx, *args); };
  });
}

}  // namespace headclone::cli
