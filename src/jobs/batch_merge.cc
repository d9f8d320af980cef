#include "jobs/batch_merge.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/atomic_file.h"

namespace headclone {

namespace {

namespace fs = std::filesystem;

struct ShardReport {
  int shard = 0, shards = 0;
  std::string file;     // the path
  nlohmann::json json;  // as read
};

// "batch-shard-I-of-N.json" (I and N decimal, 0 <= I < N) gives I and N.
bool ParseReportName(const std::string& name, int* shard, int* shards) {
  const std::string prefix = "batch-shard-", mid = "-of-", suffix = ".json";
  if (name.rfind(prefix, 0) != 0 || name.size() <= prefix.size() + suffix.size() ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;
  const std::string core = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  const size_t m = core.find(mid);
  if (m == std::string::npos) return false;
  const std::string a = core.substr(0, m), b = core.substr(m + mid.size());
  auto number = [](const std::string& s) {
    return !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!number(a) || !number(b)) return false;
  *shard = std::stoi(a), *shards = std::stoi(b);
  return *shards >= 1 && *shard < *shards;
}

// A report's fields the merge relies on, with their types (a json exception otherwise).
void CheckReportFields(const ShardReport& r) {
  if (r.json.at("shard").get<std::string>() != fmt::format("{}/{}", r.shard, r.shards))
    throw std::runtime_error("its \"shard\" is " + r.json.at("shard").dump() +
                             ", not the one its name says");
  (void)r.json.at("options").at("job");
  (void)r.json.at("seconds").get<double>();
  (void)r.json.at("cancelled").get<bool>();
  static const std::set<std::string> statuses = {"ok", "failed", "skipped", "pending"};
  for (const auto& it : r.json.at("items")) {
    (void)it.at("input").get<std::string>();
    (void)it.at("output").get<std::string>();
    (void)it.at("exit_code").get<int>();
    if (!statuses.count(it.at("status").get<std::string>()))
      throw std::runtime_error("an item's status is " + it.at("status").dump());
  }
}

// The names of the batch-shard-*.json files in `out`, sorted.
Status ReportNames(const std::string& out, std::vector<std::string>* names) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("batch-shard-", 0) == 0 && name.size() > 5 &&
        name.compare(name.size() - 5, 5, ".json") == 0)
      names->push_back(name);
  }
  if (ec) return Status::InputError(out + ": " + ec.message());
  if (names->empty())
    return Status::InputError(out + ": no shard reports (batch-shard-I-of-N.json) to merge");
  std::sort(names->begin(), names->end());
  return Status::Ok();
}

// Every batch-shard-*.json in `out`, by shard index then count.
Status ReadReports(const std::string& out, std::vector<ShardReport>* reports) {
  std::vector<std::string> names;
  if (Status s = ReportNames(out, &names); !s.ok()) return s;
  for (const std::string& name : names) {
    ShardReport r;
    r.file = (fs::path(out) / name).string();
    if (!ParseReportName(name, &r.shard, &r.shards))
      return Status::InputError(r.file +
                                ": not a shard report's name (batch-shard-I-of-N.json, I < N)");
    std::ifstream f(r.file);
    r.json = nlohmann::json::parse(f, nullptr, false);
    if (!f.is_open() || r.json.is_discarded())
      return Status::InputError(r.file + ": cannot be read as JSON");
    try {
      CheckReportFields(r);
    } catch (const std::exception& e) {
      return Status::InputError(r.file + ": not a shard report of headclone batch: " + e.what());
    }
    reports->push_back(std::move(r));
  }
  std::sort(reports->begin(), reports->end(), [](const ShardReport& a, const ShardReport& b) {
    return std::make_pair(a.shard, a.shards) < std::make_pair(b.shard, b.shards);
  });
  return Status::Ok();
}

// One split, each shard once, the same scan options, item counts of one input list, no input
// or output in two shards.
Status CheckSplit(const std::string& out, const std::vector<ShardReport>& reports) {
  const ShardReport& first = reports.front();
  for (const ShardReport& r : reports) {
    if (r.shards != first.shards)
      return Status::InputError(fmt::format(
          "{}: shard {} of {}, but {} is of {}: reports of two splits (remove the stale ones)",
          r.file, r.shard, r.shards, first.file, first.shards));
  }
  const int n = first.shards;
  for (int i = 0; i < n; ++i) {
    if (i >= static_cast<int>(reports.size()) || reports[i].shard != i)
      return Status::InputError(fmt::format(
          "{}: missing: shard {}/{} has written no report (run it, then merge)",
          (fs::path(out) / fmt::format("batch-shard-{}-of-{}.json", i, n)).string(), i, n));
  }
  size_t total = 0;
  for (const ShardReport& r : reports) total += r.json["items"].size();
  std::map<std::string, std::string> inputs, outputs;  // -> the report listing it
  for (const ShardReport& r : reports) {
    if (r.json["options"]["job"] != first.json["options"]["job"])
      return Status::InputError(r.file + ": its scan options differ from those of " + first.file +
                                " (the shards of one batch run with the same options)");
    const size_t expected = (total - r.shard + n - 1) / n;
    if (r.json["items"].size() != expected)
      return Status::InputError(fmt::format(
          "{}: {} items, but {} inputs in {} shards give shard {} {}: the shards did not see the "
          "same inputs",
          r.file, r.json["items"].size(), total, n, r.shard, expected));
    for (const auto& it : r.json["items"]) {
      for (auto* seen : {&inputs, &outputs}) {
        const std::string key = it[seen == &inputs ? "input" : "output"];
        const auto [where, fresh] = seen->emplace(key, r.file);
        if (!fresh)
          return Status::InputError(r.file + ": lists " + key + ", as " + where->second +
                                    " does: the shards overlap");
      }
    }
  }
  return Status::Ok();
}

// The merged report from checked reports: the items in input order, the counts, the reruns.
void Merge(const std::vector<ShardReport>& reports, BatchMergeSummary* s) {
  const int n = static_cast<int>(reports.size());
  s->shards = n;
  nlohmann::json items = nlohmann::json::array(), files = nlohmann::json::array(),
                 shard_seconds = nlohmann::json::array();
  double seconds = 0;
  std::set<int> rerun_shards;
  for (const ShardReport& r : reports) {
    files.push_back(fs::path(r.file).filename().string());
    shard_seconds.push_back(r.json["seconds"]);
    seconds = std::max(seconds, r.json["seconds"].get<double>());
    s->cancelled = s->cancelled || r.json["cancelled"].get<bool>();
    s->inputs += static_cast<int>(r.json["items"].size());
  }
  for (int p = 0; p < s->inputs; ++p) {
    const nlohmann::json& it = reports[p % n].json["items"][p / n];
    const std::string status = it["status"];
    s->converted += status == "ok";
    s->skipped += status == "skipped";
    s->failed += status == "failed";
    s->pending += status == "pending";
    if (status == "failed" || status == "pending") {
      s->rerun.push_back(it["input"].get<std::string>());
      rerun_shards.insert(p % n);
    }
    items.push_back(it);
  }
  s->rerun_shards.assign(rerun_shards.begin(), rerun_shards.end());
  s->report = {{"ok", s->failed == 0 && s->pending == 0},
               {"inputs", s->inputs},
               {"converted", s->converted},
               {"failed", s->failed},
               {"skipped", s->skipped},
               {"pending", s->pending},
               {"cancelled", s->cancelled},
               {"shards", n},
               {"merged_from", files},
               {"options", {{"job", reports.front().json["options"]["job"]}}},
               {"seconds", seconds},  // the slowest shard's
               {"shard_seconds", shard_seconds},
               {"rerun", s->rerun},
               {"rerun_shards", s->rerun_shards},
               {"items", items}};
}

}  // namespace

Status BatchMergeOptions::Check() const {
  if (out.empty()) return Status::InvalidArgument("batch --merge: no output folder given");
  return Status::Ok();
}

int BatchMergeSummary::ExitCode() const {
  int worst = kExitOk;
  for (const auto& it : report.at("items"))
    if (it["status"] == "failed") worst = std::max(worst, it["exit_code"].get<int>());
  return worst == kExitOk && pending ? kExitProcessing : worst;
}

Status MergeBatchShards(const BatchMergeOptions& o, BatchMergeSummary* out) {
  Status s = o.Check();
  if (!s.ok()) return s;
  std::error_code ec;
  if (!fs::is_directory(o.out, ec)) return Status::InputError(o.out + ": no such folder");
  std::vector<std::string> names;  // (looked for first: no lock file where there is nothing)
  if (!(s = ReportNames(o.out, &names)).ok()) return s;
  // Not while a shard (or another batch) works on the folder: its report is not final yet.
  FolderLock lock;
  if (!(s = FolderLock::Acquire(o.out, "batch --merge", &lock)).ok()) return s;
  std::vector<ShardReport> reports;
  if (!(s = ReadReports(o.out, &reports)).ok()) return s;
  if (!(s = CheckSplit(o.out, reports)).ok()) return s;
  BatchMergeSummary summary;
  Merge(reports, &summary);
  summary.report_path = (fs::path(o.out) / "batch.json").string();
  summary.rerun_path = (fs::path(o.out) / kBatchRerunFileName).string();
  std::string rerun;
  for (const std::string& input : summary.rerun) rerun += input + "\n";
  if (!(s = WriteTextFileAtomically(summary.rerun_path, rerun)).ok()) return s;
  s = WriteTextFileAtomically(summary.report_path, summary.report.dump(2) + "\n");
  if (!s.ok()) return s;
  *out = std::move(summary);
  return Status::Ok();
}

}  // namespace headclone
