#include "core/data_folder.h"

#include <cstdlib>
#include <filesystem>

namespace headclone {
namespace fs = std::filesystem;

std::string InstalledDataFolder() {
  // The same for the whole process: computed once.
  static const std::string folder = [] {
    std::error_code ec;
    const fs::path exe = fs::canonical("/proc/self/exe", ec);
    if (ec) return std::string();
    const fs::path data = exe.parent_path().parent_path() / "share" / "headclone";
    return fs::is_directory(data, ec) ? data.string() : std::string();
  }();
  return folder;
}

std::string FindDataPath(const char* env, const std::string& installed,
                         const std::string& compiled) {
  if (env)
    if (const char* value = std::getenv(env); value && *value) return value;
  // An installed binary uses its installed data only: a missing item is reported there, never
  // quietly taken from a source tree that happens to be on the machine.
  if (const std::string folder = InstalledDataFolder(); !folder.empty())
    return (fs::path(folder) / installed).string();
  return compiled;
}

}  // namespace headclone
