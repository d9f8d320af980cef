// The scan batch as library code (jobs/scan_batch.h): what it converts, reports, skips and leaves
// pending, on synthetic subjects written as scans (their shape is known; the fit's accuracy is
// the range-fit tests' business).
#include "jobs/scan_batch.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>

#include "core/mesh_io.h"
#include "support/fixtures.h"
#include "support/generic_head_suite.h"

namespace headclone {
namespace {

namespace fs = std::filesystem;

class ScanBatchTest : public testing::GenericHeadSuite {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("headclone_scan_batch_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "in");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A subject of the generic topology written as an OBJ scan.
  std::string WriteSubject(unsigned seed, const std::string& name) {
    RandomSubject subject;
    EXPECT_TRUE(generator_->Make(seed, RandomSubjectOptions(), &subject).ok());
    const Mesh& scan = subject.mesh;
    const std::string path = (dir_ / "in" / name).string();
    const Status written = WriteMesh(path, scan);
    EXPECT_TRUE(written.ok()) << written.message();
    return path;
  }

  ScanBatchOptions Options(const std::vector<std::string>& inputs) const {
    ScanBatchOptions o;
    o.inputs = inputs;
    o.out = (dir_ / "out").string();
    o.jobs = 1;
    o.job.fit.pipeline.texture.size = 256;  // small and quick: the texture is not under test
    o.job.fit.views.render_size = 512;
    return o;
  }

  static nlohmann::json ReadJson(const fs::path& path) {
    std::ifstream f(path);
    return nlohmann::json::parse(f, nullptr, false);
  }

  fs::path dir_;
};

TEST_F(ScanBatchTest, ConvertsEachInputReportsTheBadOneAndCallsBack) {
  const std::string good = WriteSubject(3, "subject.obj");
  const std::string bad = (dir_ / "in" / "broken.obj").string();
  testing::WriteText(bad, "v 0 0 0\nf 1 2 3\n");  // face indices out of range
  int started = 0;
  std::vector<std::pair<std::string, int>> progress;
  ScanBatchCallbacks callbacks;
  callbacks.started = [&](const std::vector<BatchItem>& items) {
    ++started;
    EXPECT_EQ(items.size(), 2u);
  };
  callbacks.progress = [&](const BatchItem& it, int done, int total) {
    progress.push_back({it.name, done});
    EXPECT_EQ(total, 2);
  };
  ScanBatchSummary summary;
  ASSERT_TRUE(RunScanBatch(Options({good, bad}), callbacks, &summary).ok());
  EXPECT_EQ(started, 1);
  ASSERT_EQ(progress.size(), 2u);
  EXPECT_EQ(progress[0].second, 1);
  EXPECT_EQ(progress[1].second, 2);
  ASSERT_EQ(summary.items.size(), 2u);
  EXPECT_EQ(summary.items[0].status, BatchItemStatus::kOk);
  EXPECT_EQ(summary.items[1].status, BatchItemStatus::kFailed);
  EXPECT_EQ(summary.items[1].exit_code, kExitInput);
  EXPECT_NE(summary.items[1].error.find("broken.obj"), std::string::npos) << summary.items[1].error;
  EXPECT_EQ(summary.converted, 1);
  EXPECT_EQ(summary.failed, 1);
  EXPECT_EQ(summary.WorstExitCode(), kExitInput);
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "subject" / "report.json"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "subject" / "head.glb"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "broken"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / ".broken.partial"));
  const nlohmann::json b = ReadJson(dir_ / "out" / "batch.json");
  ASSERT_FALSE(b.is_discarded());
  EXPECT_EQ(summary.report_path, (dir_ / "out" / "batch.json").string());
  EXPECT_EQ(b["converted"], 1);
  EXPECT_EQ(b["failed"], 1);
  EXPECT_EQ(b["items"][0]["status"], "ok");
  EXPECT_EQ(b["items"][1]["status"], "failed");
  EXPECT_EQ(b["items"][1]["exit_code"], kExitInput);
  EXPECT_TRUE(b["items"][0]["stage_seconds"].contains("read"));
  EXPECT_TRUE(b["items"][0]["stage_seconds"].contains("write"));
}

TEST_F(ScanBatchTest, CancelLeavesTheRestPendingAndResumeFinishesThem) {
  // Two subjects of different sizes: the larger file goes first.
  const std::string a = WriteSubject(5, "a.obj");
  const std::string b = WriteSubject(6, "b.obj");
  std::ofstream(b, std::ios::app) << std::string(4096, '#') << "\n";  // a comment makes b larger
  std::atomic<int> done{0};
  ScanBatchCallbacks callbacks;
  callbacks.progress = [&](const BatchItem&, int, int) { ++done; };
  callbacks.cancelled = [&]() { return done.load() >= 1; };
  ScanBatchSummary summary;
  ASSERT_TRUE(RunScanBatch(Options({a, b}), callbacks, &summary).ok());
  EXPECT_TRUE(summary.cancelled);
  ASSERT_EQ(summary.items.size(), 2u);
  EXPECT_EQ(summary.items[1].status, BatchItemStatus::kOk) << "the larger input goes first";
  EXPECT_EQ(summary.items[0].status, BatchItemStatus::kPending);
  EXPECT_EQ(summary.pending, 1);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "a"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "b" / "report.json"));
  EXPECT_EQ(ReadJson(dir_ / "out" / "batch.json")["items"][0]["status"], "pending");

  ScanBatchOptions again = Options({a, b});
  again.resume = true;
  ScanBatchSummary resumed;
  ASSERT_TRUE(RunScanBatch(again, {}, &resumed).ok());
  EXPECT_FALSE(resumed.cancelled);
  EXPECT_EQ(resumed.items[0].status, BatchItemStatus::kOk);
  EXPECT_EQ(resumed.items[1].status, BatchItemStatus::kSkipped);
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "a" / "report.json"));
}

TEST_F(ScanBatchTest, ShardsSplitTheInputsAndTheirReportsDoNotClobber) {
  const std::vector<std::string> inputs = {(dir_ / "in" / "x.obj").string(),
                                           (dir_ / "in" / "y.obj").string(),
                                           (dir_ / "in" / "z.obj").string()};
  for (const auto& in : inputs) testing::WriteText(in, "not an obj\n");  // each fails quickly
  for (int shard = 0; shard < 2; ++shard) {
    ScanBatchOptions o = Options(inputs);
    o.shard = shard, o.shards = 2;
    ScanBatchSummary summary;
    ASSERT_TRUE(RunScanBatch(o, {}, &summary).ok());
    ASSERT_EQ(summary.items.size(), shard == 0 ? 2u : 1u);
    EXPECT_EQ(summary.items[0].name, shard == 0 ? "x" : "y");
    EXPECT_EQ(summary.failed, static_cast<int>(summary.items.size()));
  }
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "batch-shard-0-of-2.json"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "batch-shard-1-of-2.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "batch.json"));
}

TEST(ScanBatchOptionsTest, CheckRefusesWhatCannotRun) {
  ScanBatchOptions o;
  o.inputs = {"a.obj"};
  o.out = "out";
  EXPECT_TRUE(o.Check().ok());
  ScanBatchOptions bad = o;
  bad.shard = 2, bad.shards = 2;
  EXPECT_EQ(bad.Check().code(), StatusCode::kInvalidArgument);
  bad = o;
  bad.jobs = 0;
  EXPECT_EQ(bad.Check().code(), StatusCode::kInvalidArgument);
  bad = o;
  bad.inputs.clear();
  EXPECT_EQ(bad.Check().code(), StatusCode::kInvalidArgument);
  bad = o;
  bad.job.output.jpeg_quality = 0;
  EXPECT_EQ(bad.Check().code(), StatusCode::kInvalidArgument);
}

TEST(BatchFolderNamesTest, NamesStayInsideTheOutputFolderAndNeverRepeat) {
  const std::vector<std::string> names =
      BatchFolderNames({"a/...wrl", "b/..wrl", "c/.x.wrl", "d/batch.json.obj", "e/s.wrl", "f/s.obj",
                        "g/batch-rerun.txt.ply"});
  EXPECT_EQ(names, (std::vector<std::string>{"__", "_", "_x", "batch.json-2", "s", "s-2",
                                             "batch-rerun.txt-2"}));
}

}  // namespace
}  // namespace headclone
