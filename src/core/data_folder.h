#pragma once
// core: where the binary finds its data (the generic head, the web viewer, the face detector).
// `cmake --install build --prefix P` puts the binary in P/bin and its data in P/share/headclone;
// a binary run from the build tree uses the source and build trees' paths compiled in. The lookup
// order of every data item: its environment variable when set and not empty, else, for an
// installed binary (share/headclone beside its bin/), the installed copy (whether or not it is
// there: an installed binary never falls back to a source tree), else the compiled-in path
// (docs/cli.md).

#include <string>

namespace headclone {

/// The installed data folder of the running executable, `<exe's folder>/../share/headclone`
/// (the executable from /proc/self/exe, symbolic links resolved): "" when it does not exist, as
/// for build/headclone and the test binaries.
std::string InstalledDataFolder();

/// A data item's path: $`env` when `env` is not null and the variable is set and not empty; else
/// InstalledDataFolder()/`installed` when there is an installed data folder; else `compiled`.
std::string FindDataPath(const char* env, const std::string& installed,
                         const std::string& compiled);

}  // namespace headclone
