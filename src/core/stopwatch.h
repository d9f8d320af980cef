#pragma once
// Elapsed wall time on the monotonic clock (std::chrono::steady_clock), in seconds: for the stage
// timings the pipelines report (PhotoHead::seconds, the scan and batch jobs' stage_seconds) and
// for the benchmarks. Header-only; nothing else in core depends on it.
//
//   const auto t = std::chrono::steady_clock::now();
//   ...;
//   seconds["deform"] = Since(t);
//
//   const Stopwatch watch;   // or, the same, with the start kept inside
//   ...;
//   const double s = watch.Seconds();

#include <chrono>

namespace headclone {

/// Seconds from t until now.
inline double Since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// A timer that starts when it is made.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  /// Seconds since the stopwatch was made.
  double Seconds() const { return Since(start_); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace headclone
