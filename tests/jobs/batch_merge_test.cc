// The shards' reports merged (jobs/batch_merge.h): known answers on hand-written reports, every
// refusal naming its file, and the reports of real shards merged back into the input order.
#include "jobs/batch_merge.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "jobs/batch_shard.h"
#include "jobs/scan_batch.h"
#include "support/fixtures.h"

namespace headclone {
namespace {

namespace fs = std::filesystem;

struct Item {
  std::string stem, status;
};

// A shard report as `batch --shard I/N` writes it, over inputs in/STEM.obj.
nlohmann::json Report(int shard, int shards, const std::vector<Item>& items,
                      bool cancelled = false) {
  nlohmann::json list = nlohmann::json::array();
  for (const Item& it : items) {
    const bool failed = it.status == "failed";
    list.push_back({{"input", "in/" + it.stem + ".obj"},
                    {"output", "out/" + it.stem},
                    {"status", it.status},
                    {"error", failed ? "in/" + it.stem + ".obj: malformed" : ""},
                    {"exit_code", failed ? 3 : 0},
                    {"seconds", 1.5},
                    {"stage_seconds", nlohmann::json::object()}});
  }
  return {{"ok", false},
          {"inputs", items.size()},
          {"cancelled", cancelled},
          {"shard", std::to_string(shard) + "/" + std::to_string(shards)},
          {"options", {{"jobs", 1}, {"job", {{"texture_size", 256}}}}},
          {"seconds", 2.0 + shard},
          {"items", list}};
}

class BatchMergeTest : public ::testing::Test {
 protected:
  void Write(int shard, int shards, const nlohmann::json& report) {
    testing::WriteText(File(shard, shards), report.dump(2));
  }
  std::string File(int shard, int shards) const {
    return dir_.path("batch-shard-" + std::to_string(shard) + "-of-" + std::to_string(shards) +
                     ".json");
  }
  // The merge's error (an input error, nothing written), or "" when it merged.
  std::string Refusal() {
    BatchMergeOptions o;
    o.out = dir_.dir().string();
    BatchMergeSummary m;
    const Status s = MergeBatchShards(o, &m);
    if (s.ok()) return "";
    EXPECT_EQ(s.code(), StatusCode::kInputError) << s.message();
    EXPECT_FALSE(fs::exists(dir_.path("batch.json")));
    EXPECT_FALSE(fs::exists(dir_.path(kBatchRerunFileName)));
    return s.message();
  }
  BatchMergeSummary Merged() {
    BatchMergeOptions o;
    o.out = dir_.dir().string();
    BatchMergeSummary m;
    const Status s = MergeBatchShards(o, &m);
    EXPECT_TRUE(s.ok()) << s.message();
    return m;
  }
  testing::TempDir dir_;
};

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(BatchMergeTest, ItemsGoBackIntoInputOrderAndTheRerunsAreListed) {
  // Five inputs a..e in two shards: a, c, e and b, d. Shard 0 was stopped before e.
  Write(0, 2, Report(0, 2, {{"a", "ok"}, {"c", "ok"}, {"e", "pending"}}, true));
  Write(1, 2, Report(1, 2, {{"b", "failed"}, {"d", "skipped"}}));
  const BatchMergeSummary m = Merged();
  EXPECT_EQ(m.shards, 2);
  EXPECT_EQ(m.inputs, 5);
  EXPECT_EQ(m.converted, 2);
  EXPECT_EQ(m.failed, 1);
  EXPECT_EQ(m.skipped, 1);
  EXPECT_EQ(m.pending, 1);
  EXPECT_TRUE(m.cancelled);
  EXPECT_EQ(m.rerun, (std::vector<std::string>{"in/b.obj", "in/e.obj"}));
  EXPECT_EQ(m.rerun_shards, (std::vector<int>{0, 1}));
  EXPECT_EQ(m.ExitCode(), 3);  // the failure's, above the pending input's 4
  EXPECT_EQ(testing::ReadText(dir_.path(kBatchRerunFileName)), "in/b.obj\nin/e.obj\n");
  const nlohmann::json b = nlohmann::json::parse(testing::ReadText(dir_.path("batch.json")));
  EXPECT_EQ(b, m.report);
  std::vector<std::string> order;
  for (const auto& it : b["items"]) order.push_back(it["output"].get<std::string>());
  EXPECT_EQ(order, (std::vector<std::string>{"out/a", "out/b", "out/c", "out/d", "out/e"}));
  EXPECT_EQ(b["ok"], false);
  EXPECT_EQ(b["seconds"], 3.0);  // the slowest shard
  EXPECT_EQ(b["merged_from"],
            (nlohmann::json{"batch-shard-0-of-2.json", "batch-shard-1-of-2.json"}));
  EXPECT_EQ(b["options"]["job"]["texture_size"], 256);
  EXPECT_EQ(b["rerun_shards"], (nlohmann::json{0, 1}));
}

TEST_F(BatchMergeTest, AllDoneMeansExitZeroAndAnEmptyRerunList) {
  testing::WriteText(dir_.path(kBatchRerunFileName), "in/stale.obj\n");  // an earlier merge's
  Write(0, 2, Report(0, 2, {{"a", "ok"}}));
  Write(1, 2, Report(1, 2, {{"b", "skipped"}}));
  BatchMergeSummary m = Merged();
  EXPECT_EQ(m.ExitCode(), 0);
  EXPECT_EQ(m.report["ok"], true);
  EXPECT_EQ(testing::ReadText(dir_.path(kBatchRerunFileName)), "");
  Write(1, 2, Report(1, 2, {{"b", "pending"}}, true));
  m = Merged();
  EXPECT_EQ(m.ExitCode(), kExitProcessing) << "inputs left pending";
  EXPECT_EQ(m.rerun_shards, (std::vector<int>{1}));
}

TEST_F(BatchMergeTest, RefusesWhatIsNotOneSplitNamingTheFile) {
  EXPECT_TRUE(Has(Refusal(), "no shard reports")) << Refusal();

  Write(0, 2, Report(0, 2, {{"a", "ok"}, {"c", "ok"}}));
  std::string e = Refusal();
  EXPECT_TRUE(Has(e, "batch-shard-1-of-2.json: missing")) << e;

  Write(1, 2, Report(1, 2, {{"b", "ok"}}));
  Write(0, 3, Report(0, 3, {{"a", "ok"}}));  // a stale report of another split
  e = Refusal();
  EXPECT_TRUE(Has(e, "batch-shard-0-of-3.json")) << e;
  EXPECT_TRUE(Has(e, "two splits")) << e;
  fs::remove(File(0, 3));

  Write(1, 2, Report(1, 2, {{"b", "ok"}, {"d", "ok"}, {"f", "ok"}}));  // 5 inputs: 3 and 2
  e = Refusal();
  EXPECT_TRUE(Has(e, "batch-shard-0-of-2.json: 2 items, but 5 inputs in 2 shards give shard 0 3"))
      << e;

  Write(1, 2, Report(1, 2, {{"c", "ok"}}));  // c in both
  e = Refusal();
  EXPECT_TRUE(Has(e, "lists in/c.obj")) << e;
  EXPECT_TRUE(Has(e, "overlap")) << e;

  nlohmann::json other = Report(1, 2, {{"b", "ok"}});
  other["options"]["job"]["texture_size"] = 512;
  Write(1, 2, other);
  e = Refusal();
  EXPECT_TRUE(Has(e, "batch-shard-1-of-2.json: its scan options differ")) << e;

  Write(1, 2, Report(0, 2, {{"b", "ok"}}));  // says it is shard 0
  e = Refusal();
  EXPECT_TRUE(Has(e, "batch-shard-1-of-2.json: not a shard report")) << e;

  nlohmann::json bad = Report(1, 2, {{"b", "ok"}});
  bad["items"][0]["status"] = "done";
  Write(1, 2, bad);
  e = Refusal();
  EXPECT_TRUE(Has(e, "\"done\"")) << e;

  testing::WriteText(File(1, 2), "{\"items\": [");
  e = Refusal();
  EXPECT_TRUE(Has(e, "batch-shard-1-of-2.json: cannot be read as JSON")) << e;

  Write(1, 2, Report(1, 2, {{"b", "ok"}}));
  testing::WriteText(dir_.path("batch-shard-one-of-2.json"), "{}");
  e = Refusal();
  EXPECT_TRUE(Has(e, "batch-shard-one-of-2.json: not a shard report's name")) << e;
  fs::remove(dir_.path("batch-shard-one-of-2.json"));
  EXPECT_EQ(Refusal(), "");
}

TEST_F(BatchMergeTest, NotWhileAShardIsRunning) {
  Write(0, 1, Report(0, 1, {{"a", "ok"}}));
  BatchLocks running;
  ASSERT_TRUE(BatchLocks::Acquire(dir_.dir().string(), 0, 2, &running).ok());
  BatchMergeOptions o;
  o.out = dir_.dir().string();
  BatchMergeSummary m;
  const Status s = MergeBatchShards(o, &m);
  EXPECT_EQ(s.code(), StatusCode::kOutputError);
  EXPECT_TRUE(Has(s.message(), "in use")) << s.message();
  o.out = dir_.path("missing");
  EXPECT_EQ(MergeBatchShards(o, &m).code(), StatusCode::kInputError);
}

TEST(BatchMergeOfRealShards, GivesTheWholeBatchsOrder) {
  testing::TempDir dir;
  fs::create_directories(dir.path("in"));
  std::vector<std::string> inputs;
  for (const char* stem : {"p", "q", "r", "s", "t"}) {
    inputs.push_back(dir.path(std::string("in/") + stem + ".obj"));
    testing::WriteText(inputs.back(), "not an obj\n");  // each fails quickly
  }
  for (int shard = 0; shard < 2; ++shard) {
    ScanBatchOptions o;
    o.inputs = {dir.path("in")};
    o.out = dir.path("out");
    o.shard = shard, o.shards = 2;
    ScanBatchSummary summary;
    ASSERT_TRUE(RunScanBatch(o, {}, &summary).ok());
  }
  BatchMergeOptions o;
  o.out = dir.path("out");
  BatchMergeSummary m;
  ASSERT_TRUE(MergeBatchShards(o, &m).ok());
  std::vector<std::string> order;
  for (const auto& it : m.report["items"]) order.push_back(it["input"].get<std::string>());
  EXPECT_EQ(order, ExpandScanInputs({dir.path("in")}));
  EXPECT_EQ(m.rerun, order);
  EXPECT_EQ(m.failed, 5);
  EXPECT_EQ(m.ExitCode(), kExitInput);
}

}  // namespace
}  // namespace headclone
