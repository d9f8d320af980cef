#pragma once
// jobs: many range scans converted into one output folder each, in parallel, resumable and
// shardable (`headclone batch`, docs/range_scans.md).
//
// Each input becomes OUT/NAME/ with the files of a scan job (jobs/scan_job.h). NAME is the
// input's stem made safe (BatchFolderNames); the job is written into OUT/.NAME.partial/ and
// renamed into place when complete, so a folder appears only whole. Nothing is ever deleted that
// is not the batch's own .NAME.partial folder or an earlier output it replaces (a folder with
// report.json, or an empty one). OUT/batch.json (batch-shard-I-of-N.json for a shard) lists
// every input's status, error, exit code and timings, and the options the batch ran with. The
// shards' reports are combined by jobs/batch_merge.h; a scheduler's array task finds its shard
// with jobs/batch_shard.h.
//
// -j N keeps to N cores: min(N, inputs) workers, each converting one scan at a time on its own
// thread with its parallel loops in a TBB arena of its own (N / workers threads), its renderer on
// one of the EGL displays (OffscreenRenderer::Displays); the largest files go first.

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "jobs/scan_job.h"

namespace headclone {

struct ScanBatchOptions {
  std::vector<std::string> inputs;  ///< scan files, or folders of them (.wrl .iv .obj .glb .ply)
  std::string out;                  ///< the output folder (created when missing)
  int jobs = 1;                     ///< cores the batch keeps to (1..64)
  bool resume = false;              ///< skip inputs whose output folder is complete
  int shard = 0, shards = 1;        ///< convert only the inputs whose position % shards == shard
  ScanJobOptions job;               ///< the fit and the outputs of every scan
  Status Check() const;
};

/// The options as batch.json records them (the effective ones: defaults filled in).
nlohmann::json OptionsJson(const ScanBatchOptions& options);

enum class BatchItemStatus {
  kPending,  ///< not started (the batch was cancelled first)
  kOk,       ///< converted
  kFailed,   ///< could not be read, fitted or written (error and exit_code say why)
  kSkipped,  ///< already converted (--resume)
};
/// "pending", "ok", "failed", "skipped": the names batch.json uses.
const char* BatchItemStatusName(BatchItemStatus status);

struct BatchItem {
  std::string input;  ///< as found (a file named, or one inside a named folder)
  std::string name;   ///< its output folder's name inside `out`
  BatchItemStatus status = BatchItemStatus::kPending;
  std::string error;                     ///< the failure's message, naming the file
  int exit_code = 0;                     ///< ExitCodeFor the failure (0 unless failed)
  double seconds = 0;                    ///< wall time of this input (read, fit, write)
  std::map<std::string, double> stages;  ///< read, the fit's stages, write
};

struct ScanBatchSummary {
  std::vector<BatchItem> items;  ///< this shard's inputs, in input order
  int converted = 0, failed = 0, skipped = 0, pending = 0;
  bool cancelled = false;   ///< the cancel callback stopped the batch before every input started
  double seconds = 0;       ///< wall time of the whole batch
  std::string report_path;  ///< the batch.json written
  std::vector<std::string> warnings;  ///< a worker that could not start (the others went on)
  /// The highest exit code among the failures (0 when none failed).
  int WorstExitCode() const;
  /// What batch.json holds: the counts, the effective options and every item.
  nlohmann::json ToJson(const ScanBatchOptions& options) const;
};

struct ScanBatchCallbacks {
  /// Before the conversions start: the items, with those skipped (--resume) or failed already
  /// (an output name taken by something else) marked.
  std::function<void(const std::vector<BatchItem>& items)> started;
  /// After each input that was converted or failed, from the worker that did it (calls are
  /// serialized): the item, and how many of the inputs to convert are done of how many.
  std::function<void(const BatchItem& item, int done, int total)> progress;
  /// Polled (from the workers: thread-safe) before each input starts; true stops the batch there:
  /// the scans being converted finish, the rest stay pending, and batch.json is written.
  std::function<bool()> cancelled;
};

/// The inputs: files named, and the scans directly inside named folders (sorted by name).
std::vector<std::string> ExpandScanInputs(const std::vector<std::string>& inputs);

/// Output folder names for the inputs, each a new name directly inside the output folder: the
/// file's stem with leading dots, control characters and separators made '_' ("." and ".." would
/// name the output folder and its parent), "-2", "-3" ... for repeats in input order, never one
/// of the batch's own names (batch.json, batch-shard-*.json, batch-rerun.txt).
std::vector<std::string> BatchFolderNames(const std::vector<std::string>& inputs);

/// Runs the batch; returns a failure only when the batch as a whole cannot run (bad options, no
/// inputs, the output folder cannot be made or is locked by another run (BatchLocks: the shards
/// of one split may share it), the models do not load,
/// batch.json cannot be written). A failed input is an item of the summary, not a failure.
Status RunScanBatch(const ScanBatchOptions& options, const ScanBatchCallbacks& callbacks,
                    ScanBatchSummary* summary);

}  // namespace headclone
