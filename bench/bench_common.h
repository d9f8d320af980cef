#pragma once
// What every benchmark's main shares: the command line (bench_args.h), the default data folder,
// timing repeated runs and their medians, error messages and the JSON on stdout. Header-only;
// the headclone_bench_common target (bench/CMakeLists.txt) gives the include path, nlohmann_json
// and HEADCLONE_SOURCE_DIR.
//
//   int main(int argc, char** argv) {
//     std::string data = bench::DefaultDataFolder();
//     int repeat = 5;
//     return bench::RunBench(argc, argv, "Usage: x_bench [--data DIR] [--repeat N]",
//                            {bench::TextOption("--data", &data),
//                             bench::IntOption("--repeat", &repeat, 1)},
//                            [&] { return Run(data, repeat); });
//   }
//
// Exit codes: 0 done, 2 bad command line (bench_args.h); by convention 3 when the inputs cannot
// be read (also a StatusError escaping Run) and 4 when the measured code fails.

#include <algorithm>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_args.h"
#include "core/status.h"
#include "core/stopwatch.h"

namespace headclone::bench {

/// ../shared/data beside the source tree: the default of the --data options.
inline std::string DefaultDataFolder() {
  return std::string(HEADCLONE_SOURCE_DIR) + "/../shared/data";
}

/// The median of v (the upper one of the middle two for an even count); 0 when v is empty.
inline double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// The element at index floor(p * (n - 1)) of the sorted v, p in [0, 1]; 0 when v is empty.
inline double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * (v.size() - 1))];
}

/// Seconds that f takes.
inline double TimeRun(const std::function<void()>& f) {
  const Stopwatch watch;
  f();
  return watch.Seconds();
}

/// Runs f n times; the seconds of each run.
inline std::vector<double> TimeRuns(int n, const std::function<void()>& f) {
  std::vector<double> seconds;
  for (int i = 0; i < n; ++i) seconds.push_back(TimeRun(f));
  return seconds;
}

/// Runs f n times, appending the seconds of each run to *seconds; stops at the first run that
/// fails and returns its status (that run is not timed).
inline Status TimeRuns(int n, const std::function<Status()>& f, std::vector<double>* seconds) {
  for (int i = 0; i < n; ++i) {
    const Stopwatch watch;
    Status s = f();
    if (!s.ok()) return s;
    seconds->push_back(watch.Seconds());
  }
  return Status::Ok();
}

/// Writes "what: message" (or the message alone) to stderr; returns exit_code.
inline int Fail(const Status& s, int exit_code, const std::string& what = "") {
  const std::string prefix = what.empty() ? "" : what + ": ";
  std::fprintf(stderr, "%s%s\n", prefix.c_str(), s.message().c_str());
  return exit_code;
}

/// Writes the results to stdout (indented JSON); returns 0, main's exit code.
inline int PrintJson(const nlohmann::json& results) {
  std::printf("%s\n", results.dump(2).c_str());
  return 0;
}

/// A benchmark's main: the command line (ParseBenchArgs), then run(), whose value main returns. A
/// StatusError thrown out of run() is reported (exit code 3).
inline int RunBench(int argc, char** argv, const std::string& usage,
                    const std::vector<BenchOption>& options, const std::function<int()>& run) {
  int exit_code = 0;
  if (!ParseBenchArgs(argc, argv, usage, options, &exit_code)) return exit_code;
  try {
    return run();
  } catch (const StatusError& e) {
    return Fail(e.status, 3);
  }
}

}  // namespace headclone::bench
