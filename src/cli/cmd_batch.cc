// headclone batch INPUTS... --out DIR: many range scans, one output folder each, in parallel,
// resumable and shardable.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <tbb/task_arena.h>

#include "cli/command.h"
#include "cli/scan_job.h"
#include "core/atomic_file.h"
#include "render/offscreen_renderer.h"

namespace headclone::cli {

void AddScanFitOptions(CLI::App* cmd, ScanFitOptions* fit, PhotoOutputOptions* output,
                       bool* no_fine, bool* no_refine);

namespace {

namespace fs = std::filesystem;

struct BatchArgs {
  std::vector<std::string> inputs;
  std::string out, shard;
  int jobs = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 64);
  bool resume = false;
  ScanFitOptions fit;
  PhotoOutputOptions output;
  bool no_fine = false, no_refine = false;
};

struct Item {
  std::string input, name;
  std::string status = "pending";  // ok, failed, skipped
  std::string error;
  int exit_code = 0;
  double seconds = 0;
  std::map<std::string, double> stages;
};

const std::vector<std::string> kScanExtensions = {".wrl", ".iv", ".obj", ".glb", ".ply"};

// Files named on the command line, and the scans directly inside named folders (sorted).
std::vector<std::string> ExpandInputs(const std::vector<std::string>& inputs) {
  std::vector<std::string> out;
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(in, ec)) {
        const std::string ext = LowerExtension(e.path().string());
        if (e.is_regular_file(ec) &&
            std::find(kScanExtensions.begin(), kScanExtensions.end(), ext) != kScanExtensions.end())
          found.push_back(e.path().string());
      }
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else {
      out.push_back(in);  // a missing file is reported as that input's failure
    }
  }
  return out;
}

// The batch's own names in --out, which no scan's folder may take.
bool IsReservedName(const std::string& name) {
  const std::string shard_prefix = "batch-shard-";
  return name == "batch.json" || (name.rfind(shard_prefix, 0) == 0 && name.size() > 5 &&
                                  name.compare(name.size() - 5, 5, ".json") == 0);
}

// A folder name for a file's stem that can only name a new folder directly inside --out: leading
// dots become '_' ('.' and '..' would be --out itself and its parent, and a hidden name could be
// taken for the batch's own ".NAME.partial" folders), as do control characters and separators.
std::string SafeFolderName(const std::string& stem) {
  std::string out;
  for (const char ch : stem) {
    const auto c = static_cast<unsigned char>(ch);
    out += (c < 0x20 || c == 0x7f || c == '/' || c == '\\') ? '_' : ch;
  }
  for (size_t k = 0; k < out.size() && out[k] == '.'; ++k) out[k] = '_';
  return out.empty() ? "scan" : out;
}

// Output folder names: the file's safe stem, "-2", "-3" ... for repeats (in input order), never
// one of the batch's own names and never a name given to an earlier input.
std::vector<std::string> FolderNames(const std::vector<std::string>& inputs) {
  std::set<std::string> used;
  std::vector<std::string> out;
  for (const auto& in : inputs) {
    const std::string base = SafeFolderName(fs::path(in).stem().string());
    std::string name = base;
    for (int k = 2; used.count(name) || IsReservedName(name); ++k)
      name = fmt::format("{}-{}", base, k);
    used.insert(name);
    out.push_back(name);
  }
  return out;
}

// What may be replaced at OUT/NAME: nothing (absent), or a folder an earlier batch wrote (it has
// report.json) or an empty one. A file, a link or somebody else's folder is left alone and the
// input fails with this message.
Status CheckReplaceable(const fs::path& final_dir) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(final_dir, ec);
  if (ec || st.type() == fs::file_type::not_found) return Status::Ok();
  const bool ours =
      st.type() == fs::file_type::directory &&
      (fs::is_regular_file(final_dir / "report.json", ec) || fs::is_empty(final_dir, ec));
  if (ours) return Status::Ok();
  return Status::OutputError(final_dir.string() +
                             ": exists and is not an output folder of headclone (no "
                             "report.json); it is left as it is, so this input is not converted");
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
  Progress(int total, bool quiet) : total_(total), quiet_(quiet), tty_(isatty(STDERR_FILENO)) {
    start_ = std::chrono::steady_clock::now();
  }
  void Done(const Item& it) {
    std::lock_guard<std::mutex> lock(mu_);
    ++done_;
    if (quiet_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = done_ ? elapsed / done_ * (total_ - done_) : 0;
    const std::string what = it.status == "failed"
                                 ? "failed: " + it.error
                                 : fmt::format("{} ({:.1f} s)", it.status, it.seconds);
    if (tty_) {
      const int width = 30, fill = total_ ? width * done_ / total_ : width;
      std::fprintf(stderr, "\r\033[K%s\n", fmt::format("{}: {}", it.name, what).c_str());
      std::fprintf(stderr, "[%s%s] %d/%d  elapsed %s  ETA %s", std::string(fill, '#').c_str(),
                   std::string(width - fill, '.').c_str(), done_, total_, Clock(elapsed).c_str(),
                   Clock(eta).c_str());
      if (done_ == total_) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "[%d/%d] %s: %s  (ETA %s)\n", done_, total_, it.name.c_str(),
                   what.c_str(), Clock(eta).c_str());
    }
    std::fflush(stderr);
  }

 private:
  int total_, done_ = 0;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mu_;
};

}  // namespace

void RegisterBatch(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<BatchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "batch", "Convert many range scans into animatable heads, one output folder each");
  cmd->footer(
      "Examples:\n"
      "  headclone batch scans/ --out heads/ -j 2\n"
      "  headclone batch a.wrl b.obj c.glb --out heads/ --resume\n"
      "  headclone batch scans/ --out heads/ --shard "
      "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT\n\n"
      "Each input becomes DIR/<stem>/ with the files of `headclone scan`; a folder appears only\n"
      "when complete. A scan that cannot be read or fitted is reported and the rest go on.\n"
      "DIR/batch.json (batch-shard-I-of-N.json with --shard) lists every input's status,\n"
      "error and timings. Exit code 0 when every input converted, else the highest exit code\n"
      "among the failures. See docs/range_scans.md.");
  cmd->add_option("INPUTS", args->inputs,
                  "Scan files, or folders of them (.wrl .iv .obj .glb .ply)")
      ->required();
  cmd->add_option("--out", args->out, "Output folder")->required();
  cmd->add_option(
         "-j,--jobs", args->jobs,
         "Scans converted at once; the batch keeps to this many cores (the default: one per "
         "core, at most 64)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_flag("--resume", args->resume,
                "Skip inputs whose output folder is complete (partial ones are redone)");
  cmd->add_option("--shard", args->shard,
                  "I/N: convert only the inputs whose position modulo N is I (0-based)");
  AddScanFitOptions(cmd, &args->fit, &args->output, &args->no_fine, &args->no_refine);
  cmd->callback([&ctx, args]() {
    ctx.run = [&ctx, args]() {
      int shard = 0, shards = 1;
      if (!args->shard.empty() && !ParseShard(args->shard, &shard, &shards))
        return Fail(ctx, Status::InvalidArgument("--shard must be I/N with 0 <= I < N, got '" +
                                                 args->shard + "'"));
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<std::string> all = ExpandInputs(args->inputs);
      if (all.empty()) return Fail(ctx, Status::InputError("no scans found in the inputs"));
      const std::vector<std::string> names = FolderNames(all);
      std::vector<Item> items;
      for (size_t i = 0; i < all.size(); ++i) {
        if (static_cast<int>(i % shards) != shard) continue;
        Item it;
        it.input = all[i];
        it.name = names[i];
        items.push_back(std::move(it));
      }
      if (Status made = MakeOutputFolder(args->out); !made.ok()) return Fail(ctx, made);
      std::error_code ec;
      // One batch (or scan) at a time on a folder: a second one is refused at once.
      FolderLock lock;
      Status locked = FolderLock::Acquire(args->out, "batch", &lock);
      if (!locked.ok()) return Fail(ctx, locked);
      // Finished outputs are skipped with --resume; leftovers of interrupted runs (the
      // ".NAME.partial" folders this batch's names give, nothing else) are removed. An input
      // whose folder name is taken by something that is not an earlier output fails here.
      std::vector<size_t> todo;
      for (size_t i = 0; i < items.size(); ++i) {
        const fs::path final_dir = fs::path(args->out) / items[i].name;
        fs::remove_all(fs::path(args->out) / ("." + items[i].name + ".partial"), ec);
        if (args->resume && fs::is_regular_file(final_dir / "report.json", ec)) {
          items[i].status = "skipped";
        } else if (Status r = CheckReplaceable(final_dir); !r.ok()) {
          items[i].status = "failed";
          items[i].error = r.message();
          items[i].exit_code = ExitCodeFor(r);
        } else {
          todo.push_back(i);
        }
      }
      // The largest files first (a scan's time grows with its size): the workers then finish
      // close together instead of one converting the last large scan alone.
      std::vector<uintmax_t> bytes(items.size(), 0);
      for (size_t i : todo) {
        const uintmax_t n = fs::file_size(items[i].input, ec);
        bytes[i] = ec ? 0 : n;
      }
      std::stable_sort(todo.begin(), todo.end(),
                       [&](size_t a, size_t b) { return bytes[a] > bytes[b]; });
      // -j N keeps to N cores (what a scheduler allots): min(N, inputs) workers, each converting
      // one scan at a time on its own thread with its parallel loops in an arena of its own
      // (N / workers threads: the worker's thread alone when there are N workers, so that a
      // loop's pieces stay on the core whose caches hold its scan; docs/range_scans.md has the
      // measurements).
      // Their renderers are spread over the EGL displays (OffscreenRenderer::Displays: two with
      // Mesa's software device, each a rasterizer of its own, so that one worker's renders do
      // not queue behind the other's), and each display's rasterizer gets N / displays threads
      // unless LP_NUM_THREADS says otherwise (read when a display's first context is made).
      const int workers = std::max(1, std::min<int>(args->jobs, static_cast<int>(todo.size())));
      const int displays = std::min(OffscreenRenderer::Displays(), workers);
      if (!std::getenv("LP_NUM_THREADS"))
        setenv("LP_NUM_THREADS", std::to_string(std::max(1, args->jobs / displays)).c_str(), 1);
      GenericHead head;
      Status s = LoadGenericHead(DefaultGenericModelsFolder(), &head);
      if (!s.ok()) return Fail(ctx, s);
      ScanFitOptions fit = args->fit;
      fit.fine.enabled = !args->no_fine;
      fit.refine.enabled = !args->no_refine;
      std::unique_ptr<ScanFitter> first;
      if (!todo.empty() && !(s = ScanFitter::Create(head, fit, &first)).ok()) return Fail(ctx, s);
      const int skipped = static_cast<int>(std::count_if(
          items.begin(), items.end(), [](const Item& it) { return it.status == "skipped"; }));
      for (const Item& it : items)
        if (it.status == "failed") spdlog::error("{}", it.error);
      if (!ctx.flags.quiet && skipped)
        spdlog::info("{} of {} inputs already converted (--resume)", skipped, items.size());
      Progress progress(static_cast<int>(todo.size()), ctx.flags.quiet);
      std::atomic<size_t> next{0};
      std::mutex first_mu;
      // The last scan's loops run in an arena of N threads (isolated: its thread waiting in a
      // loop takes only that loop's pieces), where TBB's pool thread helps as soon as a core
      // comes free: three full LPS scans at -j 2, the third took 0.78-0.79 s instead of
      // 0.94-1.01 s.
      tbb::task_arena all_cores(args->jobs);
      auto convert = [&](const ScanFitter* fitter) {
        tbb::task_arena own_cores(std::max(1, args->jobs / workers));
        for (size_t k = next++; k < todo.size(); k = next++) {
          Item& it = items[todo[k]];
          const auto a = std::chrono::steady_clock::now();
          const fs::path partial = fs::path(args->out) / ("." + it.name + ".partial");
          const fs::path final_dir = fs::path(args->out) / it.name;
          ScanJobResult jr;
          Status st;
          auto one = [&]() {
            Mesh scan;
            st = ReadScan(it.input, &scan);
            const double read_seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
            if (st.ok())
              st = ConvertScan(*fitter, head, it.input, scan, partial.string(), args->output, &jr);
            jr.seconds["read"] = read_seconds;  // (ConvertScan's result holds its own stages)
          };
          if (workers > 1 && k + 1 == todo.size())
            all_cores.execute([&]() { tbb::this_task_arena::isolate(one); });
          else
            own_cores.execute(one);
          std::error_code e;
          if (st.ok()) st = CheckReplaceable(final_dir);
          if (st.ok()) {
            fs::remove_all(final_dir, e);
            fs::rename(partial, final_dir, e);
            if (e) st = Status::OutputError(final_dir.string() + ": " + e.message());
          }
          if (!st.ok()) fs::remove_all(partial, e);
          it.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
          it.stages = jr.seconds;
          it.status = st.ok() ? "ok" : "failed";
          it.error = st.ok() ? "" : st.message();
          it.exit_code = ExitCodeFor(st);
          progress.Done(it);
        }
      };
      std::vector<std::thread> threads;
      std::vector<Status> thread_status(workers - 1);
      for (int w = 1; w < workers; ++w) {  // worker 0 (this thread) has the first fitter
        threads.emplace_back([&, w]() {
          std::unique_ptr<ScanFitter> mine;
          {
            std::lock_guard<std::mutex> lock(first_mu);
            thread_status[w - 1] = first->Clone(&mine, w % displays);
          }
          if (thread_status[w - 1].ok()) convert(mine.get());
        });
      }
      if (!todo.empty()) convert(first.get());
      for (auto& t : threads) t.join();
      for (const auto& ts : thread_status)
        if (!ts.ok()) spdlog::warn("a worker could not start: {}", ts.message());

      // batch.json and the summary table.
      int ok = 0, failed = 0, worst = 0;
      nlohmann::json list = nlohmann::json::array();
      for (const auto& it : items) {
        ok += it.status == "ok";
        failed += it.status == "failed";
        worst = std::max(worst, it.exit_code);
        list.push_back({{"input", it.input},
                        {"output", (fs::path(args->out) / it.name).string()},
                        {"status", it.status},
                        {"error", it.error},
                        {"exit_code", it.exit_code},
                        {"seconds", it.seconds},
                        {"stage_seconds", it.stages}});
      }
      const double total =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const nlohmann::json summary{{"ok", failed == 0},
                                   {"inputs", items.size()},
                                   {"converted", ok},
                                   {"failed", failed},
                                   {"skipped", skipped},
                                   {"jobs", args->jobs},
                                   {"shard", fmt::format("{}/{}", shard, shards)},
                                   {"seconds", total},
                                   {"items", list}};
      const std::string json_name =
          shards == 1 ? "batch.json" : fmt::format("batch-shard-{}-of-{}.json", shard, shards);
      s = WriteTextFileAtomically((fs::path(args->out) / json_name).string(),
                                  summary.dump(2) + "\n");
      if (!s.ok()) return Fail(ctx, s);
      if (ctx.flags.json) {
        PrintJson(ctx, summary);
      } else if (!ctx.flags.quiet) {
        size_t w = 5;
        for (const auto& it : items) w = std::max(w, it.name.size());
        std::cout << fmt::format("{:<{}}  {:<8}  {:>8}  {}\n", "input", w, "status", "seconds",
                                 "error");
        for (const auto& it : items)
          std::cout << fmt::format("{:<{}}  {:<8}  {:>8.2f}  {}\n", it.name, w, it.status,
                                   it.seconds, it.error);
        std::cout << fmt::format("{} converted, {} failed, {} skipped in {:.1f} s; {}\n", ok,
                                 failed, skipped, total,
                                 (fs::path(args->out) / json_name).string());
      }
      return worst;
    };
  });
}

}  // namespace headclone::cli
