#include "core/json_file.h"

#include <fstream>

namespace headclone {

Status ReadJsonFile(const std::string& path, nlohmann::json* j) {
  std::ifstream in(path);
  if (!in) return Status::InputError(path + ": cannot open");
  try {
    *j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    return Status::InputError(path + ": malformed JSON: " + e.what());
  }
  return Status::Ok();
}

}  // namespace headclone
