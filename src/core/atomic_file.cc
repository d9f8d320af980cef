#include "core/atomic_file.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <filesystem>
#include <fstream>

namespace headclone {
namespace fs = std::filesystem;

namespace {
std::string TempPathFor(const fs::path& path) {
  static std::atomic<int> counter{0};
  // Keep the extension last: some writers (OpenImageIO) pick the format from it.
  const std::string name = "." + path.stem().string() + ".tmp" + std::to_string(::getpid()) + "_" +
                           std::to_string(counter++) + path.extension().string();
  return (path.parent_path() / name).string();
}
}  // namespace

Status WriteFileAtomically(const std::string& path,
                           const std::function<Status(const std::string&)>& write) {
  const fs::path dest(path);
  std::error_code ec;
  if (!dest.parent_path().empty() && !fs::is_directory(dest.parent_path(), ec)) {
    return Status::OutputError(path + ": folder '" + dest.parent_path().string() +
                               "' does not exist");
  }
  const std::string tmp = TempPathFor(dest);
  Status status;
  try {
    status = write(tmp);
  } catch (const StatusError& e) {
    status = e.status;
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  if (!status.ok()) {
    fs::remove(tmp, ec);
    return status;
  }
  fs::rename(tmp, dest, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return Status::OutputError(path + ": cannot rename temporary file into place: " + ec.message());
  }
  return Status::Ok();
}

Status WriteTextFileAtomically(const std::string& path, const std::string& contents) {
  return WriteFileAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) return Status::OutputError(path + ": cannot open for writing");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) return Status::OutputError(path + ": write failed (disk full?)");
    return Status::Ok();
  });
}

std::string LowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace headclone
