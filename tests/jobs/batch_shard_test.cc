// A scheduler's array task's shard (jobs/batch_shard.h) from an injected environment (the tests
// never read the real one), and the locks that let the shards of one split share a folder.
#include "jobs/batch_shard.h"

#include <gtest/gtest.h>

#include <map>

#include "support/fixtures.h"

namespace headclone {
namespace {

AutoShardOptions From(const std::map<std::string, std::string>& env, int count = 0) {
  AutoShardOptions o;
  o.count = count;
  o.env = [env](const char* name) -> const char* {
    const auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  return o;
}

// The shard, or the error's message (with "error: " first).
std::string Shard(const AutoShardOptions& o) {
  ShardChoice c;
  const Status s = ShardFromEnvironment(o, &c);
  if (!s.ok()) {
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << s.message();
    return "error: " + s.message();
  }
  return std::to_string(c.shard) + "/" + std::to_string(c.shards);
}

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

const std::map<std::string, std::string> kSlurmTask2Of4 = {{"SLURM_JOB_ID", "17"},
                                                           {"SLURM_ARRAY_TASK_ID", "2"},
                                                           {"SLURM_ARRAY_TASK_COUNT", "4"},
                                                           {"SLURM_ARRAY_TASK_MIN", "0"},
                                                           {"SLURM_ARRAY_TASK_MAX", "3"}};

TEST(AutoShard, SlurmArrayTaskIsItsShard) {
  EXPECT_EQ(Shard(From(kSlurmTask2Of4)), "2/4");
  EXPECT_EQ(Shard(From(kSlurmTask2Of4, 4)), "2/4");  // the count given agrees
  ShardChoice c;
  ASSERT_TRUE(ShardFromEnvironment(From(kSlurmTask2Of4), &c).ok());
  EXPECT_TRUE(Has(c.source, "SLURM_ARRAY_TASK_ID=2")) << c.source;
  // Without _MIN and _MAX (an older Slurm) the count alone is taken.
  EXPECT_EQ(Shard(From({{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_COUNT", "1"}})), "0/1");
}

TEST(AutoShard, ASlurmTaskResubmittedAloneNeedsTheCount) {
  // sbatch --array=2: an array of one task, id 2.
  const std::map<std::string, std::string> alone = {{"SLURM_ARRAY_TASK_ID", "2"},
                                                    {"SLURM_ARRAY_TASK_COUNT", "1"},
                                                    {"SLURM_ARRAY_TASK_MIN", "2"},
                                                    {"SLURM_ARRAY_TASK_MAX", "2"}};
  const std::string without = Shard(From(alone));
  EXPECT_TRUE(Has(without, "task ids 2..2 for 1 tasks")) << without;
  EXPECT_TRUE(Has(without, "--shard-count")) << without;
  EXPECT_EQ(Shard(From(alone, 4)), "2/4");
}

TEST(AutoShard, InconsistentSlurmArraysAreRefused) {
  auto with = [](std::map<std::string, std::string> env,
                 const std::map<std::string, std::string>& changes) {
    for (const auto& [k, v] : changes) env[k] = v;
    return env;
  };
  // --array=1-4: ids 1..4 for 4 tasks.
  std::string e = Shard(
      From(with(kSlurmTask2Of4, {{"SLURM_ARRAY_TASK_MIN", "1"}, {"SLURM_ARRAY_TASK_MAX", "4"}})));
  EXPECT_TRUE(Has(e, "--array=0-3")) << e;
  // --array=0-6:2: ids 0..6 for 4 tasks.
  e = Shard(From(with(kSlurmTask2Of4, {{"SLURM_ARRAY_TASK_MAX", "6"}})));
  EXPECT_TRUE(Has(e, "task ids 0..6 for 4 tasks")) << e;
  // A count given that the array exceeds.
  e = Shard(From(kSlurmTask2Of4, 3));
  EXPECT_TRUE(Has(e, "--shard-count 3 disagrees")) << e;
  // The index at or above the count.
  e = Shard(From({{"SLURM_ARRAY_TASK_ID", "5"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  EXPECT_TRUE(Has(e, "shard 5 is not below the number of shards, 4")) << e;
  e = Shard(From({{"SLURM_ARRAY_TASK_ID", "2"}}));
  EXPECT_TRUE(Has(e, "SLURM_ARRAY_TASK_COUNT is not")) << e;
  e = Shard(From(with(kSlurmTask2Of4, {{"SLURM_ARRAY_TASK_ID", "2x"}})));
  EXPECT_TRUE(Has(e, "SLURM_ARRAY_TASK_ID='2x' is not a non-negative integer")) << e;
  e = Shard(From(with(kSlurmTask2Of4, {{"SLURM_ARRAY_TASK_COUNT", "-4"}})));
  EXPECT_TRUE(Has(e, "SLURM_ARRAY_TASK_COUNT='-4'")) << e;
}

TEST(AutoShard, KubernetesIndexedJobNeedsTheCount) {
  EXPECT_EQ(Shard(From({{"JOB_COMPLETION_INDEX", "7"}}, 16)), "7/16");
  std::string e = Shard(From({{"JOB_COMPLETION_INDEX", "7"}}));
  EXPECT_TRUE(Has(e, "--shard-count N")) << e;
  e = Shard(From({{"JOB_COMPLETION_INDEX", "16"}}, 16));
  EXPECT_TRUE(Has(e, "shard 16 is not below the number of shards, 16")) << e;
  EXPECT_TRUE(Has(e, "JOB_COMPLETION_INDEX=16")) << e;
}

TEST(AutoShard, NoSchedulerOrTwoAreRefused) {
  std::string e = Shard(From({}));
  EXPECT_TRUE(Has(e, "neither SLURM_ARRAY_TASK_ID")) << e;
  e = Shard(From({{"SLURM_JOB_ID", "17"}}));
  EXPECT_TRUE(Has(e, "not an array task")) << e;
  e = Shard(From({{"SLURM_ARRAY_TASK_ID", "1"},
                  {"SLURM_ARRAY_TASK_COUNT", "2"},
                  {"JOB_COMPLETION_INDEX", "1"}},
                 2));
  EXPECT_TRUE(Has(e, "both")) << e;
  AutoShardOptions bad = From(kSlurmTask2Of4, -1);
  EXPECT_EQ(bad.Check().code(), StatusCode::kInvalidArgument);
}

TEST(BatchLocks, ShardsOfOneSplitShareAFolderAndNothingElseDoes) {
  testing::TempDir dir;
  const std::string out = dir.path("");
  BatchLocks zero, one, again, whole, other;
  ASSERT_TRUE(BatchLocks::Acquire(out, 0, 4, &zero).ok());
  ASSERT_TRUE(BatchLocks::Acquire(out, 1, 4, &one).ok()) << "another shard of the split";
  Status s = BatchLocks::Acquire(out, 1, 4, &again);
  EXPECT_EQ(s.code(), StatusCode::kOutputError);
  EXPECT_TRUE(Has(s.message(), "batch shard 1/4")) << s.message();
  s = BatchLocks::Acquire(out, 0, 1, &whole);
  EXPECT_EQ(s.code(), StatusCode::kOutputError) << "a whole batch beside shards";
  EXPECT_TRUE(Has(s.message(), "in use")) << s.message();
  s = BatchLocks::Acquire(out, 0, 2, &other);
  EXPECT_EQ(s.code(), StatusCode::kOutputError) << "a shard of another split";
  EXPECT_TRUE(Has(s.message(), "another split")) << s.message();
  zero = BatchLocks();
  one = BatchLocks();
  EXPECT_TRUE(BatchLocks::Acquire(out, 0, 2, &other).ok()) << "the first split has finished";
  EXPECT_EQ(BatchLocks::Acquire(out, 0, 1, &whole).code(), StatusCode::kOutputError);
  other = BatchLocks();
  EXPECT_TRUE(BatchLocks::Acquire(out, 0, 1, &whole).ok());
  EXPECT_EQ(BatchLocks::Acquire(out, 3, 4, &zero).code(), StatusCode::kOutputError)
      << "a shard beside a whole batch";
}

}  // namespace
}  // namespace headclone
