#pragma once
// edits.json: the operator's surface edits (inflations, cross sketches, reliefs) that the editor
// saves beside features.json and `headclone photos --edits FILE` replays on the head it makes
// (docs/editor.md gives the format). Pixels are those of the normalized photos, as in
// features.json.

#include <string>
#include <vector>

#include "editor/surface_edits.h"

namespace headclone {

/// The edits as edits.json keeps them (pretty-printed JSON, a trailing newline).
std::string EditsJson(const SurfaceEdits& edits);
/// Writes EditsJson atomically to `path`.
Status WriteEditsJson(const std::string& path, const SurfaceEdits& edits);
/// Reads an edits.json (one without "inflations" or "cross_sketches", as the editor wrote before
/// them, has none);
/// errors name the file and the entry.
Status ReadEditsJson(const std::string& path, SurfaceEdits* edits);

}  // namespace headclone
