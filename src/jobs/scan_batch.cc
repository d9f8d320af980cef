#include "jobs/scan_batch.h"

#include <fmt/format.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

#include "core/atomic_file.h"
#include "core/stopwatch.h"
#include "jobs/batch_merge.h"
#include "jobs/batch_shard.h"
#include "render/offscreen_renderer.h"

namespace headclone {

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kScanExtensions = {".wrl", ".iv", ".obj", ".glb", ".ply"};

// The batch's own names in the output folder, which no scan's folder may take.
bool IsReservedName(const std::string& name) {
  const std::string shard_prefix = "batch-shard-";
  return name == "batch.json" || name == kBatchRerunFileName ||
         (name.rfind(shard_prefix, 0) == 0 && name.size() > 5 &&
          name.compare(name.size() - 5, 5, ".json") == 0);
}

// A folder name for a file's stem that can only name a new folder directly inside the output
// folder: leading dots become '_' ('.' and '..' would be the output folder itself and its
// parent, and a hidden name could be taken for the batch's own ".NAME.partial" folders), as do
// control characters and separators.
std::string SafeFolderName(const std::string& stem) {
  std::string out;
  for (const char ch : stem) {
    const auto c = static_cast<unsigned char>(ch);
    out += (c < 0x20 || c == 0x7f || c == '/' || c == '\\') ? '_' : ch;
  }
  for (size_t k = 0; k < out.size() && out[k] == '.'; ++k) out[k] = '_';
  return out.empty() ? "scan" : out;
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

void MarkFailed(const Status& s, BatchItem* item) {
  item->status = BatchItemStatus::kFailed;
  item->error = s.message();
  item->exit_code = ExitCodeFor(s);
}

std::string PartialFolder(const ScanBatchOptions& o, const BatchItem& it) {
  return (fs::path(o.out) / ("." + it.name + ".partial")).string();
}

// This shard's items; leftovers of interrupted runs (the ".NAME.partial" folders of these names,
// nothing else) removed; finished outputs skipped with --resume; an input whose folder name is
// taken by something that is not an earlier output failed. Returns the items to convert, the
// largest files first (a scan's time grows with its size: the workers then finish close together
// instead of one converting the last large scan alone).
std::vector<size_t> PlanItems(const ScanBatchOptions& o, const std::vector<std::string>& all,
                              std::vector<BatchItem>* items) {
  const std::vector<std::string> names = BatchFolderNames(all);
  for (size_t i = 0; i < all.size(); ++i) {
    if (static_cast<int>(i % o.shards) != o.shard) continue;
    BatchItem it;
    it.input = all[i];
    it.name = names[i];
    items->push_back(std::move(it));
  }
  std::error_code ec;
  std::vector<size_t> todo;
  for (size_t i = 0; i < items->size(); ++i) {
    BatchItem& it = (*items)[i];
    const fs::path final_dir = fs::path(o.out) / it.name;
    fs::remove_all(PartialFolder(o, it), ec);
    if (o.resume && fs::is_regular_file(final_dir / "report.json", ec)) {
      it.status = BatchItemStatus::kSkipped;
    } else if (Status r = CheckReplaceable(final_dir); !r.ok()) {
      MarkFailed(r, &it);
    } else {
      todo.push_back(i);
    }
  }
  std::vector<uintmax_t> bytes(items->size(), 0);
  for (size_t i : todo) {
    const uintmax_t n = fs::file_size((*items)[i].input, ec);
    bytes[i] = ec ? 0 : n;
  }
  std::stable_sort(todo.begin(), todo.end(),
                   [&](size_t a, size_t b) { return bytes[a] > bytes[b]; });
  return todo;
}

// One input: read, fit, write into its .partial folder, renamed into place when complete.
void ConvertItem(const ScanBatchOptions& o, const ScanFitter& fitter, const GenericHead& head,
                 tbb::task_arena* arena, bool isolate, BatchItem* it) {
  const Stopwatch watch;
  const fs::path partial = PartialFolder(o, *it);
  const fs::path final_dir = fs::path(o.out) / it->name;
  ScanJobSummary jr;
  Status st;
  auto one = [&]() {
    Mesh scan;
    st = ReadScan(it->input, &scan);
    const double read_seconds = watch.Seconds();
    if (st.ok())
      st = ConvertScan(fitter, head, it->input, scan, partial.string(), o.job.output, &jr);
    jr.seconds["read"] = read_seconds;  // (ConvertScan's summary holds its own stages)
  };
  if (isolate)
    arena->execute([&]() { tbb::this_task_arena::isolate(one); });
  else
    arena->execute(one);
  std::error_code e;
  if (st.ok()) st = CheckReplaceable(final_dir);
  if (st.ok()) {
    fs::remove_all(final_dir, e);
    fs::rename(partial, final_dir, e);
    if (e) st = Status::OutputError(final_dir.string() + ": " + e.message());
  }
  if (!st.ok()) fs::remove_all(partial, e);
  it->seconds = watch.Seconds();
  it->stages = jr.seconds;
  if (st.ok()) {
    it->status = BatchItemStatus::kOk;
    it->error.clear();
    it->exit_code = 0;
  } else {
    MarkFailed(st, it);
  }
}

// The workers: `workers` threads, this one among them, taking the next input in turn; worker w
// renders on EGL display w % `displays`.
void ConvertAll(const ScanBatchOptions& o, int workers, int displays, const GenericHead& head,
                const ScanFitter& first, const std::vector<size_t>& todo,
                const ScanBatchCallbacks& callbacks, std::vector<BatchItem>* items, bool* cancelled,
                std::vector<std::string>* warnings) {
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;  // the clones' creation, the progress callback
  int done = 0;
  // The last scan's loops run in an arena of N threads (isolated: its thread waiting in a loop
  // takes only that loop's pieces), where TBB's pool thread helps as soon as a core comes free:
  // three full LPS scans at -j 2, the third took 0.78-0.79 s instead of 0.94-1.01 s.
  tbb::task_arena all_cores(o.jobs);
  auto convert = [&](const ScanFitter* fitter) {
    tbb::task_arena own_cores(std::max(1, o.jobs / workers));
    for (size_t k = next++; k < todo.size(); k = next++) {
      if (stop || (callbacks.cancelled && callbacks.cancelled())) {
        stop = true;
        break;
      }
      BatchItem& it = (*items)[todo[k]];
      const bool last = workers > 1 && k + 1 == todo.size();
      ConvertItem(o, *fitter, head, last ? &all_cores : &own_cores, last, &it);
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (callbacks.progress) callbacks.progress(it, done, static_cast<int>(todo.size()));
    }
  };
  std::vector<std::thread> threads;
  std::vector<Status> made(workers - 1);
  for (int w = 1; w < workers; ++w) {  // worker 0 (this thread) has the first fitter
    threads.emplace_back([&, w]() {
      std::unique_ptr<ScanFitter> mine;
      {
        std::lock_guard<std::mutex> lock(mu);
        made[w - 1] = first.Clone(&mine, w % displays);
      }
      if (made[w - 1].ok()) convert(mine.get());
    });
  }
  if (!todo.empty()) convert(&first);
  for (auto& t : threads) t.join();
  for (const Status& m : made)
    if (!m.ok()) warnings->push_back("a worker could not start: " + m.message());
  *cancelled = stop;
}

}  // namespace

nlohmann::json OptionsJson(const ScanBatchOptions& o) {
  return {{"jobs", o.jobs},
          {"resume", o.resume},
          {"shard", o.shard},
          {"shards", o.shards},
          {"job", OptionsJson(o.job)}};
}

Status ScanBatchOptions::Check() const {
  if (inputs.empty()) return Status::InvalidArgument("batch: no inputs given");
  if (out.empty()) return Status::InvalidArgument("batch: no output folder given");
  if (jobs < 1 || jobs > 64) return Status::InvalidArgument("batch: jobs must be in 1..64");
  if (shards < 1 || shard < 0 || shard >= shards)
    return Status::InvalidArgument("batch: the shard must be I/N with 0 <= I < N");
  return job.Check();
}

const char* BatchItemStatusName(BatchItemStatus status) {
  switch (status) {
    case BatchItemStatus::kPending:
      return "pending";
    case BatchItemStatus::kOk:
      return "ok";
    case BatchItemStatus::kFailed:
      return "failed";
    case BatchItemStatus::kSkipped:
      return "skipped";
  }
  return "pending";
}

int ScanBatchSummary::WorstExitCode() const {
  int worst = 0;
  for (const auto& it : items) worst = std::max(worst, it.exit_code);
  return worst;
}

nlohmann::json ScanBatchSummary::ToJson(const ScanBatchOptions& options) const {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& it : items) {
    list.push_back({{"input", it.input},
                    {"output", (fs::path(options.out) / it.name).string()},
                    {"status", BatchItemStatusName(it.status)},
                    {"error", it.error},
                    {"exit_code", it.exit_code},
                    {"seconds", it.seconds},
                    {"stage_seconds", it.stages}});
  }
  return {{"ok", failed == 0 && !cancelled},
          {"inputs", items.size()},
          {"converted", converted},
          {"failed", failed},
          {"skipped", skipped},
          {"pending", pending},
          {"cancelled", cancelled},
          {"jobs", options.jobs},
          {"shard", fmt::format("{}/{}", options.shard, options.shards)},
          {"options", OptionsJson(options)},
          {"seconds", seconds},
          {"items", list}};
}

std::vector<std::string> ExpandScanInputs(const std::vector<std::string>& inputs) {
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

std::vector<std::string> BatchFolderNames(const std::vector<std::string>& inputs) {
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

Status RunScanBatch(const ScanBatchOptions& o, const ScanBatchCallbacks& callbacks,
                    ScanBatchSummary* out) {
  Status s = o.Check();
  if (!s.ok()) return s;
  const Stopwatch watch;
  const std::vector<std::string> all = ExpandScanInputs(o.inputs);
  if (all.empty()) return Status::InputError("no scans found in the inputs");
  if (!(s = MakeOutputFolder(o.out)).ok()) return s;
  // One batch (or scan) at a time on a folder, or the shards of one split side by side: anything
  // else is refused at once.
  BatchLocks locks;
  if (!(s = BatchLocks::Acquire(o.out, o.shard, o.shards, &locks)).ok()) return s;
  ScanBatchSummary summary;
  const std::vector<size_t> todo = PlanItems(o, all, &summary.items);
  // Each display's rasterizer gets N / displays threads unless LP_NUM_THREADS says otherwise
  // (read when a display's first context is made; docs/range_scans.md has the measurements).
  const int workers = std::max(1, std::min<int>(o.jobs, static_cast<int>(todo.size())));
  const int displays = std::min(OffscreenRenderer::Displays(), workers);
  if (!std::getenv("LP_NUM_THREADS"))
    setenv("LP_NUM_THREADS", std::to_string(std::max(1, o.jobs / displays)).c_str(), 1);
  GenericHead head;
  if (!(s = LoadGenericHead(DefaultGenericModelsFolder(), &head)).ok()) return s;
  std::unique_ptr<ScanFitter> first;
  if (!todo.empty() && !(s = ScanFitter::Create(head, o.job.fit, &first)).ok()) return s;
  if (callbacks.started) callbacks.started(summary.items);
  if (!todo.empty())
    ConvertAll(o, workers, displays, head, *first, todo, callbacks, &summary.items,
               &summary.cancelled, &summary.warnings);
  for (const auto& it : summary.items) {
    summary.converted += it.status == BatchItemStatus::kOk;
    summary.failed += it.status == BatchItemStatus::kFailed;
    summary.skipped += it.status == BatchItemStatus::kSkipped;
    summary.pending += it.status == BatchItemStatus::kPending;
  }
  summary.seconds = watch.Seconds();
  const std::string json_name =
      o.shards == 1 ? "batch.json" : fmt::format("batch-shard-{}-of-{}.json", o.shard, o.shards);
  summary.report_path = (fs::path(o.out) / json_name).string();
  s = WriteTextFileAtomically(summary.report_path, summary.ToJson(o).dump(2) + "\n");
  if (!s.ok()) return s;
  *out = std::move(summary);
  return Status::Ok();
}

}  // namespace headclone
