#pragma once
// Outputs are written to a temporary file next to their destination and renamed into place, so an
// error never leaves a half-written file behind.

#include <functional>
#include <string>

#include "core/status.h"

namespace headclone {

/// Calls `write(tmp_path)` with a temporary path in the destination's folder, then renames the
/// temporary file to `path`. When `write` fails (or throws StatusError) the temporary file is
/// removed and `path` is untouched.
Status WriteFileAtomically(const std::string& path,
                           const std::function<Status(const std::string& tmp_path)>& write);

/// Writes a whole string (text formats) atomically.
Status WriteTextFileAtomically(const std::string& path, const std::string& contents);

/// Creates an output folder (and its parents) when missing; `*created` (optional) tells whether
/// this call made it. An output error with the system's reason otherwise.
Status MakeOutputFolder(const std::string& folder, bool* created = nullptr);

/// A lock on an output folder (flock on FOLDER/.headclone.lock, exclusive unless asked), held
/// while the object lives: a second batch or scan on the same folder is refused at once instead
/// of racing the first one's renames (the shards of one batch: jobs/batch_shard.h). The kernel
/// releases it when the process ends, also after SIGKILL, so a stale lock file never blocks a
/// rerun. The lock file stays in the folder (it is empty of data).
class FolderLock {
 public:
  static constexpr const char* kLockFileName = ".headclone.lock";

  FolderLock() = default;
  ~FolderLock();
  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  /// kExclusive: one holder at a time. kShared: any number of shared holders side by side, but
  /// never beside an exclusive one (the shards of one batch share the folder's lock).
  enum class Mode { kExclusive, kShared };

  /// Locks `folder` (which must exist); `what` ("batch", "scan") goes into the lock file for the
  /// message another process gets. An output error when the folder is locked already.
  static Status Acquire(const std::string& folder, const std::string& what, FolderLock* lock);
  /// The same with a mode and a lock file of another name in `folder` (a hidden name: outputs
  /// never take one).
  static Status Acquire(const std::string& folder, const std::string& file_name,
                        const std::string& what, Mode mode, FolderLock* lock);

 private:
  int fd_ = -1;
};

/// Lower-case extension with the dot (".wrl"), or "" when there is none.
std::string LowerExtension(const std::string& path);

}  // namespace headclone
