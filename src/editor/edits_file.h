#pragma once
// edits.json: the operator's surface edits (reliefs) that the editor saves beside features.json
// and `headclone photos --edits FILE` replays on the head it makes (docs/editor.md gives the
// format). Pixels are those of the normalized photos, as in features.json.

#include <string>
#include <vector>

#include "editor/relief.h"

namespace headclone {

/// The reliefs as edits.json keeps them (pretty-printed JSON, a trailing newline).
std::string EditsJson(const std::vector<ReliefEdit>& reliefs);
/// Writes EditsJson atomically to `path`.
Status WriteEditsJson(const std::string& path, const std::vector<ReliefEdit>& reliefs);
/// Reads an edits.json; errors name the file and the entry.
Status ReadEditsJson(const std::string& path, std::vector<ReliefEdit>* reliefs);

}  // namespace headclone
