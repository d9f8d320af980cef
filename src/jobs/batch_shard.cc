#include "jobs/batch_shard.h"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>

namespace headclone {

namespace {

namespace fs = std::filesystem;

const char* kShardLockPrefix = ".headclone-shard-";

// One environment variable: absent (false, no error), a non-negative integer, or an error.
bool ReadIndex(const EnvironmentLookup& env, const char* name, int* value, Status* error) {
  const char* text = env(name);
  if (!text) return false;
  const std::string s = text;
  const bool digits = !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == s.npos;
  if (!digits) {
    *error = Status::InvalidArgument(
        fmt::format("--shard auto: {}='{}' is not a non-negative integer", name, s));
    return false;
  }
  *value = std::stoi(s);
  return true;
}

// Slurm: the task id is the shard; the count is SLURM_ARRAY_TASK_COUNT or the one given, and
// the array's ids must lie in 0..count-1.
Status SlurmShard(const AutoShardOptions& o, int id, ShardChoice* choice) {
  Status error;
  int count = 0, min = 0, max = 0;
  const bool has_count = ReadIndex(o.env, "SLURM_ARRAY_TASK_COUNT", &count, &error);
  const bool has_min = error.ok() && ReadIndex(o.env, "SLURM_ARRAY_TASK_MIN", &min, &error);
  const bool has_max = error.ok() && ReadIndex(o.env, "SLURM_ARRAY_TASK_MAX", &max, &error);
  if (!error.ok()) return error;
  choice->source = fmt::format("SLURM_ARRAY_TASK_ID={}", id);
  if (has_count) choice->source += fmt::format(", SLURM_ARRAY_TASK_COUNT={}", count);
  if (has_min && has_max)
    choice->source += fmt::format(", SLURM_ARRAY_TASK_MIN..MAX={}..{}", min, max);
  if (o.count == 0) {
    if (!has_count)
      return Status::InvalidArgument(
          "--shard auto: SLURM_ARRAY_TASK_ID is set but "
          "SLURM_ARRAY_TASK_COUNT is not; give --shard-count N");
    if ((has_min && min != 0) || (has_max && max != count - 1))
      return Status::InvalidArgument(fmt::format(
          "--shard auto: the Slurm array runs task ids {}..{} for {} tasks ({}); shards need "
          "--array=0-{} (or --shard-count N, the number of shards, for tasks resubmitted alone)",
          min, max, count, choice->source, count - 1));
    choice->shards = count;
  } else {
    if ((has_max && max >= o.count) || (has_count && count > o.count))
      return Status::InvalidArgument(fmt::format(
          "--shard auto: --shard-count {} disagrees with the Slurm array ({}): its task ids must "
          "lie in 0..{}",
          o.count, choice->source, o.count - 1));
    choice->shards = o.count;
    choice->source += fmt::format(", --shard-count {}", o.count);
  }
  choice->shard = id;
  return Status::Ok();
}

}  // namespace

Status AutoShardOptions::Check() const {
  if (count < 0) return Status::InvalidArgument("--shard-count must be at least 1");
  return Status::Ok();
}

Status ShardFromEnvironment(const AutoShardOptions& options, ShardChoice* choice) {
  Status s = options.Check();
  if (!s.ok()) return s;
  AutoShardOptions o = options;
  if (!o.env) o.env = [](const char* name) -> const char* { return std::getenv(name); };
  int slurm = 0, k8s = 0;
  const bool has_slurm = ReadIndex(o.env, "SLURM_ARRAY_TASK_ID", &slurm, &s);
  const bool has_k8s = s.ok() && ReadIndex(o.env, "JOB_COMPLETION_INDEX", &k8s, &s);
  if (!s.ok()) return s;
  ShardChoice c;
  if (has_slurm && has_k8s) {
    return Status::InvalidArgument(fmt::format(
        "--shard auto: both SLURM_ARRAY_TASK_ID={} and JOB_COMPLETION_INDEX={} are set; give "
        "--shard I/N",
        slurm, k8s));
  } else if (has_slurm) {
    if (!(s = SlurmShard(o, slurm, &c)).ok()) return s;
  } else if (has_k8s) {
    c.source = fmt::format("JOB_COMPLETION_INDEX={}, --shard-count {}", k8s, o.count);
    if (o.count == 0)
      return Status::InvalidArgument(
          "--shard auto: JOB_COMPLETION_INDEX is set (a Kubernetes Indexed Job) but the number of "
          "shards is not known: give --shard-count N (the Job's completions)");
    c.shard = k8s, c.shards = o.count;
  } else {
    return Status::InvalidArgument(
        o.env("SLURM_JOB_ID")
            ? "--shard auto: a Slurm job but not an array task (no SLURM_ARRAY_TASK_ID): submit "
              "it with sbatch --array=0-(N-1)"
            : "--shard auto: neither SLURM_ARRAY_TASK_ID (a Slurm job array) nor "
              "JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) is set");
  }
  if (c.shard >= c.shards)
    return Status::InvalidArgument(
        fmt::format("--shard auto: shard {} is not below the number of shards, {} ({})", c.shard,
                    c.shards, c.source));
  *choice = c;
  return Status::Ok();
}

Status BatchLocks::Acquire(const std::string& out, int shard, int shards, BatchLocks* locks) {
  BatchLocks l;
  if (shards == 1) {
    Status s = FolderLock::Acquire(out, "batch", &l.folder_);
    if (s.ok()) *locks = std::move(l);
    return s;
  }
  const std::string what = fmt::format("batch shard {}/{}", shard, shards);
  Status s = FolderLock::Acquire(out, FolderLock::kLockFileName, what, FolderLock::Mode::kShared,
                                 &l.folder_);
  if (!s.ok()) return s;
  const std::string mine = fmt::format("{}{}-of-{}.lock", kShardLockPrefix, shard, shards);
  s = FolderLock::Acquire(out, mine, what, FolderLock::Mode::kExclusive, &l.shard_);
  if (!s.ok()) return s;
  // A shard of another split (another N) holds its lock: its inputs overlap ours. Ours is held
  // before the others are looked at, so of two splits starting together at least one sees the
  // other and stops.
  std::error_code ec;
  const std::string tail = fmt::format("-of-{}.lock", shards);
  for (const auto& e : fs::directory_iterator(out, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(kShardLockPrefix, 0) != 0 || name.size() < tail.size() ||
        name.compare(name.size() - tail.size(), tail.size(), tail) == 0)
      continue;
    FolderLock other;
    s = FolderLock::Acquire(out, name, what, FolderLock::Mode::kExclusive, &other);
    if (!s.ok())
      return Status::OutputError(out + ": a shard of another split (" + name +
                                 ") is running on this folder; its inputs overlap shard " +
                                 fmt::format("{}/{}", shard, shards) +
                                 "'s: wait for it or choose another --out");
  }
  *locks = std::move(l);
  return Status::Ok();
}

}  // namespace headclone
