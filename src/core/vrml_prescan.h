#pragma once
// The check of a VRML97 or Open Inventor file's text before Coin3D parses it (vrml_prescan.cc).
// Internal to core: only vrml_read.cc calls it.

#include <map>
#include <string>

#include "core/status.h"

namespace headclone {

/// Nesting of { and [ that a file may have: Coin's parser recurses once per level and overflows
/// the stack somewhere past 6,000 nested nodes (a Transform is two levels); real files have tens.
/// The reader's traversal refuses a scene graph deeper than this as a cycle.
inline constexpr int kMaxVrmlNesting = 1000;

/// Checks the text of the VRML97 or Inventor file `path` before Coin parses it, because Coin
/// opens the files its URLs name itself while parsing (a FIFO there blocks forever, a path outside
/// the folder is read) and recurses once per nesting level: every string a file field holds
/// follows ResolveFileReference's rules, the nesting stays within kMaxVrmlNesting, and no number
/// is beyond float range (Coin reads those as 0). Compressed and binary files are refused: their
/// strings cannot be checked here. On success `*for_coin` is the text with every file field's
/// string replaced by the absolute path it resolves to, and `*original_of` maps each such path to
/// the string the file wrote.
Status PrescanVrmlText(const std::string& path, std::string* for_coin,
                       std::map<std::string, std::string>* original_of);

}  // namespace headclone
