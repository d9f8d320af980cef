#pragma once
// A JSON file read whole, with the file named in every error (features.json, the generic head's
// tables, the editor's edits).

#include <nlohmann/json.hpp>
#include <string>

#include "core/status.h"

namespace headclone {

/// Errors (InputError): the file cannot be opened; it is not JSON (the parser's message).
Status ReadJsonFile(const std::string& path, nlohmann::json* j);

}  // namespace headclone
