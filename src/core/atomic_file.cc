#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace headclone {
namespace fs = std::filesystem;

namespace {
// The system's text for the last error (iostreams keep errno as the failing call set it).
std::string ErrnoText() { return errno ? std::strerror(errno) : "unknown error (disk full?)"; }

std::string TempPathFor(const fs::path& path) {
  static std::atomic<int> counter{0};
  // Keep the extension last: some writers (OpenImageIO) pick the format from it.
  // Appended piece by piece: "." + a temporary string trips GCC 12's -Wrestrict false positive
  // (GCC bug 105329, the insert at 0 of operator+(const char*, string&&)).
  std::string name = ".";
  name += path.stem().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += '_';
  name += std::to_string(counter++);
  name += path.extension().string();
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
    std::error_code cleanup;  // (its own code: the rename's error is the one to report)
    fs::remove(tmp, cleanup);
    return Status::OutputError(path + ": cannot rename temporary file into place: " + ec.message());
  }
  return Status::Ok();
}

Status WriteTextFileAtomically(const std::string& path, const std::string& contents) {
  return WriteFileAtomically(path, [&](const std::string& tmp) {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary);
    if (!out) return Status::OutputError(path + ": cannot open for writing: " + ErrnoText());
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) return Status::OutputError(path + ": write failed: " + ErrnoText());
    return Status::Ok();
  });
}

Status MakeOutputFolder(const std::string& folder, bool* created) {
  std::error_code ec;
  const bool existed = fs::exists(folder, ec);
  fs::create_directories(folder, ec);
  if (ec) return Status::OutputError(folder + ": cannot create the output folder: " + ec.message());
  if (created) *created = !existed;
  return Status::Ok();
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor releases the lock
}

FolderLock::FolderLock(FolderLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

FolderLock& FolderLock::operator=(FolderLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

Status FolderLock::Acquire(const std::string& folder, const std::string& what, FolderLock* lock) {
  return Acquire(folder, kLockFileName, what, Mode::kExclusive, lock);
}

Status FolderLock::Acquire(const std::string& folder, const std::string& file_name,
                           const std::string& what, Mode mode, FolderLock* lock) {
  const std::string file = (fs::path(folder) / file_name).string();
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) {
    return Status::OutputError(folder + ": cannot open the lock file " + file_name + ": " +
                               std::strerror(errno));
  }
  if (::flock(fd, (mode == Mode::kShared ? LOCK_SH : LOCK_EX) | LOCK_NB) != 0) {
    const int err = errno;
    std::string holder;
    char buf[64] = {};
    if (err == EWOULDBLOCK && ::pread(fd, buf, sizeof(buf) - 1, 0) > 0) holder = buf;
    ::close(fd);
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    if (err == EWOULDBLOCK) {
      return Status::OutputError(
          folder + ": the output folder is in use by another headclone " +
          (holder.empty() ? std::string("process") : "process (" + holder + ")") +
          "; wait for it to finish or choose another --out");
    }
    return Status::OutputError(folder + ": cannot lock " + file_name + ": " + std::strerror(err));
  }
  const std::string mine = "pid " + std::to_string(::getpid()) + ", " + what + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, mine.data(), mine.size(), 0) < 0) {
    // The lock holds without the note; the note only makes the other process's message clearer.
  }
  *lock = FolderLock();
  lock->fd_ = fd;
  return Status::Ok();
}

std::string LowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace headclone
