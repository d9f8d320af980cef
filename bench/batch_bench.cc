// batch_bench: throughput of the scan batch (jobs/scan_batch.h, `headclone batch`) at several job
// counts, as JSON on stdout.
//
// The input is --copies copies of each Lee Perry-Smith scan (front and full, with the scan's
// texture beside them) in a temporary folder. Each job count runs the batch once per --repeat,
// the job counts taking turns, each run in a process of its own (a fork calling RunScanBatch; the
// Mesa rasterizers, TBB's pool and LP_NUM_THREADS are per process, as for `headclone batch`);
// the figures are the medians: the process's wall time (model loading included), the time the
// batch itself reports, and the mean per-scan stage times from batch.json. The speed-ups are
// against the first job count given (by default -j 1, which runs every scan on one thread: -j N
// keeps to N cores), the median of each repeat's own ratio.
//
// Usage: batch_bench [--data DIR] [--copies N] [--jobs 1,2] [--repeat R] [--binary PATH]
// (--binary: run that headclone build's `batch` instead, to compare two versions on the same
// machine state)

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bench_common.h"
#include "jobs/scan_batch.h"

extern char** environ;

namespace {
namespace fs = std::filesystem;
using headclone::bench::Median;

// One batch over `in` into `dir` at -j `jobs`, in a child process: `binary`'s `batch` when
// given, else a fork calling RunScanBatch. Returns the child's exit status.
int RunBatch(const std::string& binary, const fs::path& in, const fs::path& dir, int jobs) {
  if (binary.empty()) {
    const pid_t pid = ::fork();
    if (pid < 0) return -1;
    if (pid == 0) {
      headclone::ScanBatchOptions o;
      o.inputs = {in.string()};
      o.out = dir.string();
      o.jobs = jobs;
      headclone::ScanBatchSummary summary;
      const headclone::Status s = headclone::RunScanBatch(o, {}, &summary);
      if (!s.ok()) std::fprintf(stderr, "%s\n", s.message().c_str());
      ::_exit(s.ok() ? summary.WorstExitCode() : headclone::ExitCodeFor(s));
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  const std::string j = std::to_string(jobs);
  std::vector<std::string> argv_s = {binary,       "batch", in.string(), "--out",
                                     dir.string(), "-j",    j,           "--quiet"};
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (::posix_spawn(&pid, binary.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int Run(const std::string& binary, const std::string& data, int copies,
        const std::vector<int>& jobs, int repeat) {
  const fs::path lps = fs::path(data) / "scans" / "lee-perry-smith";
  const fs::path tmp =
      fs::temp_directory_path() / ("headclone_batch_bench_" + std::to_string(::getpid()));
  const fs::path in = tmp / "scans";
  std::error_code ec;
  fs::create_directories(in, ec);
  for (const char* name : {"lps_front_scan.wrl", "lps_full_scan.wrl", "Map-COL.jpg"}) {
    if (!fs::is_regular_file(lps / name, ec)) {
      std::fprintf(stderr, "%s: missing (pass --data)\n", (lps / name).c_str());
      fs::remove_all(tmp, ec);
      return 3;
    }
  }
  fs::copy_file(lps / "Map-COL.jpg", in / "Map-COL.jpg", ec);
  for (int c = 0; c < copies; ++c) {
    fs::copy_file(lps / "lps_front_scan.wrl", in / ("front_" + std::to_string(c) + ".wrl"), ec);
    fs::copy_file(lps / "lps_full_scan.wrl", in / ("full_" + std::to_string(c) + ".wrl"), ec);
  }
  nlohmann::json out;
  out["binary"] = binary.empty() ? "in-process (RunScanBatch)" : binary;
  out["scans"] = 2 * copies;
  out["cores"] = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  // The job counts take turns within each repeat, so that a change in the machine's speed (other
  // virtual machines on the host) falls on all of them alike; each repeat's speed-up is its own
  // ratio, and the figures are medians over the repeats.
  std::map<int, std::vector<double>> wall, batch;
  std::map<int, std::map<std::string, std::vector<double>>> stages;
  for (int r = 0; r < repeat; ++r) {
    for (const int j : jobs) {
      const fs::path dir = tmp / ("out_j" + std::to_string(j));
      fs::remove_all(dir, ec);
      const headclone::Stopwatch watch;
      const int rc = RunBatch(binary, in, dir, j);
      wall[j].push_back(watch.Seconds());
      if (rc != 0) {
        std::fprintf(stderr, "batch -j %d into %s: exit status %d\n", j, dir.c_str(), rc);
        fs::remove_all(tmp, ec);
        return 4;
      }
      std::ifstream f(dir / "batch.json");
      const nlohmann::json b = nlohmann::json::parse(f, nullptr, false);
      if (b.is_discarded() || b.value("converted", 0) != 2 * copies) {
        std::fprintf(stderr, "%s: not every scan converted\n", (dir / "batch.json").c_str());
        fs::remove_all(tmp, ec);
        return 4;
      }
      batch[j].push_back(b["seconds"].get<double>());
      std::map<std::string, double> sum;
      for (const auto& it : b["items"]) {
        sum["scan"] += it["seconds"].get<double>();
        for (const auto& [k, v] : it["stage_seconds"].items()) sum[k] += v.get<double>();
      }
      for (const auto& [k, v] : sum) stages[j][k].push_back(v / (2 * copies));
    }
  }
  const int base = jobs[0];
  for (const int j : jobs) {
    nlohmann::json o;
    o["wall_seconds"] = Median(wall[j]);
    o["batch_seconds"] = Median(batch[j]);
    o["batch_seconds_all"] = batch[j];
    o["scans_per_minute"] = 60.0 * 2 * copies / Median(wall[j]);
    for (const auto& [k, v] : stages[j]) o["mean_seconds_per_scan"][k] = Median(v);
    if (j != base) {
      std::vector<double> by_wall, by_batch;
      for (int r = 0; r < repeat; ++r) {
        by_wall.push_back(wall[base][r] / wall[j][r]);
        by_batch.push_back(batch[base][r] / batch[j][r]);
      }
      o["speedup_wall"] = Median(by_wall);
      o["speedup_batch"] = Median(by_batch);
      o["speedup_batch_all"] = by_batch;
    }
    out["jobs"][std::to_string(j)] = o;
  }
  fs::remove_all(tmp, ec);
  return headclone::bench::PrintJson(out);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace headclone::bench;
  std::string data = DefaultDataFolder();
  std::string binary;  // empty: the batch of this build, in-process
  int copies = 8, repeat = 1;
  std::vector<int> jobs = {1, 2};
  const BenchOption job_list{"--jobs",
                             [&jobs](const std::string& v) {
                               jobs.clear();
                               std::stringstream ss(v);
                               for (std::string t; std::getline(ss, t, ',');) {
                                 int n = 0;
                                 if (!IntOption("", &n, 1).set(t)) return false;
                                 jobs.push_back(n);
                               }
                               return !jobs.empty();
                             },
                             "job counts >= 1 separated by commas"};
  return RunBench(argc, argv,
                  "Usage: batch_bench [--data DIR] [--copies N] [--jobs 1,2] [--repeat R] "
                  "[--binary PATH]",
                  {TextOption("--data", &data), TextOption("--binary", &binary),
                   IntOption("--copies", &copies, 1), IntOption("--repeat", &repeat, 1), job_list},
                  [&] { return Run(binary, data, copies, jobs, repeat); });
}
