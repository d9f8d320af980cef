#pragma once
// The benchmarks' peak-memory figure.

#include <fstream>
#include <string>

namespace headclone {

/// VmHWM of this process in MB (0 where /proc/self/status does not say).
inline double PeakMemoryMb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

}  // namespace headclone
