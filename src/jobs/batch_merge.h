#pragma once
// jobs: the shards' reports of one batch combined into one (`headclone batch --merge OUT`,
// docs/range_scans.md).
//
// Every OUT/batch-shard-I-of-N.json of one split (N the same, each I once) is read; the items go
// back into the order of the batch's input list (item k of shard i was input k * N + i), so
// OUT/batch.json lists them as one batch over the same inputs would. The inputs that failed or
// stayed pending are listed in batch.json ("rerun") and in OUT/batch-rerun.txt, one a line, with
// the shards they belong to ("rerun_shards": those shards run again with --resume convert
// exactly these inputs).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/status.h"

namespace headclone {

/// The rerun list's name in the output folder (no scan's folder takes it).
inline constexpr const char* kBatchRerunFileName = "batch-rerun.txt";

struct BatchMergeOptions {
  std::string out;  ///< the output folder the shards wrote into
  Status Check() const;
};

struct BatchMergeSummary {
  int shards = 0;  ///< N
  int inputs = 0, converted = 0, failed = 0, skipped = 0, pending = 0;
  bool cancelled = false;               ///< a shard was stopped by a signal
  std::vector<std::string> rerun;       ///< the failed and pending inputs, in input order
  std::vector<int> rerun_shards;        ///< the shards they belong to
  std::string report_path, rerun_path;  ///< OUT/batch.json, OUT/batch-rerun.txt
  nlohmann::json report;                ///< what batch.json holds now
  /// 0 when every input converted or was skipped; otherwise the highest exit code among the
  /// failures, or kExitProcessing (4) when none failed but some are pending (a shard stopped).
  int ExitCode() const;
};

/// Merges the shard reports in options.out, holding the folder's lock (refused while a shard
/// runs). An input error naming the file when a report is unreadable or malformed, the reports
/// are of different splits, a shard is missing or reported twice, two shards list the same input
/// or output, their scan options differ, or their item counts do not come from one input list;
/// nothing is written then. An output error when batch.json or the rerun list cannot be written.
Status MergeBatchShards(const BatchMergeOptions& options, BatchMergeSummary* summary);

}  // namespace headclone
