#pragma once
// jobs: the shard of a batch a scheduler's array task converts (`headclone batch --shard auto`,
// docs/range_scans.md), and the locks that let the shards of one batch write into one output
// folder side by side.
//
// Slurm job arrays set SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT (and _MIN, _MAX); a
// Kubernetes Indexed Job sets JOB_COMPLETION_INDEX and nothing that gives the count, which is
// then given (--shard-count). A task resubmitted alone (`sbatch --array=2`) is an array of one:
// its count is given too.

#include <functional>
#include <string>

#include "core/atomic_file.h"
#include "core/status.h"

namespace headclone {

/// An environment variable's value, or nullptr when it is not set (std::getenv; the tests pass
/// their own).
using EnvironmentLookup = std::function<const char*(const char* name)>;

struct AutoShardOptions {
  /// The number of shards: 0 takes SLURM_ARRAY_TASK_COUNT (an array submitted with
  /// --array=0-(N-1)). Needed for a Kubernetes Indexed Job (its completions) and for Slurm tasks
  /// resubmitted on their own; with Slurm it must agree with the array (no task id at or above it).
  int count = 0;
  EnvironmentLookup env;  ///< empty: the process's environment (std::getenv)
  Status Check() const;
};

struct ShardChoice {
  int shard = 0, shards = 1;
  std::string source;  ///< the variables it came from, as "SLURM_ARRAY_TASK_ID=2, ..."
};

/// The shard from the scheduler's environment. An invalid argument, naming the variables and
/// their values, when neither scheduler's index is set (or both are), a value is not a
/// non-negative integer, the index is not below the count, the count is missing (Kubernetes), or
/// the Slurm array does not run 0..count-1 (--array=1-4, a step, a count that disagrees).
Status ShardFromEnvironment(const AutoShardOptions& options, ShardChoice* choice);

/// The locks a batch holds on its output folder while it runs. A whole batch (shards == 1)
/// holds OUT/.headclone.lock exclusively, as `scan` does. A shard holds it shared, beside its
/// own OUT/.headclone-shard-I-of-N.lock exclusively: the shards of one split run side by side on
/// one folder, while a second run of the same shard, a whole batch, a `scan`, or a shard of
/// another split (whose inputs overlap this one's) is refused at once (exit 5).
class BatchLocks {
 public:
  static Status Acquire(const std::string& out, int shard, int shards, BatchLocks* locks);

 private:
  FolderLock folder_, shard_;
};

}  // namespace headclone
