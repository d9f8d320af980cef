#pragma once
// The benchmarks' command lines: "--name VALUE" pairs and --help. An unknown name, a missing
// value or a value that is not a number is reported with the usage line, and the benchmark does
// not run (exit code 2; --help: the usage, exit code 0). bench_common.h (RunBench) wraps it for
// the benchmarks' main()s.

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace headclone::bench {

struct BenchOption {
  std::string name;                             ///< "--repeat"
  std::function<bool(const std::string&)> set;  ///< false: the value is not valid
  std::string what;                             ///< what a valid value is, for the message
};

/// Text, integer (at least `min`) and real options, written into *value when given.
inline BenchOption TextOption(const std::string& name, std::string* value) {
  return {name, [value](const std::string& v) { return *value = v, true; }, "a value"};
}
inline BenchOption IntOption(const std::string& name, int* value, int min) {
  return {name,
          [value, min](const std::string& v) {
            char* end = nullptr;
            const long n = std::strtol(v.c_str(), &end, 10);
            if (v.empty() || *end != '\0' || n < min || n > 1000000) return false;
            *value = static_cast<int>(n);
            return true;
          },
          "an integer >= " + std::to_string(min)};
}
inline BenchOption RealOption(const std::string& name, double* value) {
  return {name,
          [value](const std::string& v) {
            char* end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            if (v.empty() || *end != '\0') return false;
            *value = x;
            return true;
          },
          "a number"};
}

/// True when the benchmark should run; otherwise *exit_code says how main returns.
inline bool ParseBenchArgs(int argc, char** argv, const std::string& usage,
                           const std::vector<BenchOption>& options, int* exit_code) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("%s\n", usage.c_str());
      *exit_code = 0;
      return false;
    }
    const BenchOption* o = nullptr;
    for (const auto& candidate : options)
      if (candidate.name == a) o = &candidate;
    std::string problem;
    if (!o) {
      problem = "unknown option '" + a + "'";
    } else if (i + 1 >= argc) {
      problem = a + " needs " + o->what;
    } else if (!o->set(argv[++i])) {
      problem = a + " needs " + o->what + ", got '" + argv[i] + "'";
    }
    if (!problem.empty()) {
      std::fprintf(stderr, "%s\n%s\n", problem.c_str(), usage.c_str());
      *exit_code = 2;
      return false;
    }
  }
  return true;
}

}  // namespace headclone::bench
