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

/// Lower-case extension with the dot (".wrl"), or "" when there is none.
std::string LowerExtension(const std::string& path);

}  // namespace headclone
