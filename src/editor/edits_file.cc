#include "editor/edits_file.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/json_file.h"

namespace headclone {

namespace {

nlohmann::json Points(const std::vector<Eigen::Vector2d>& p) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& q : p) a.push_back({q.x(), q.y()});
  return a;
}

// Points of entry `what`, finite and within any photo.
Status ReadPoints(const nlohmann::json& j, const std::string& what,
                  std::vector<Eigen::Vector2d>* out) {
  for (const auto& q : j) {
    const double x = q.at(0), y = q.at(1);
    if (!std::isfinite(x) || !std::isfinite(y) || std::abs(x) > 1e6 || std::abs(y) > 1e6)
      return Status::InputError(what + " has a point beyond any photo");
    out->emplace_back(x, y);
  }
  return Status::Ok();
}

}  // namespace

std::string EditsJson(const std::vector<ReliefEdit>& reliefs) {
  nlohmann::json list = nlohmann::json::array();
  for (const ReliefEdit& r : reliefs) {
    nlohmann::json strokes = nlohmann::json::array();
    for (const ReliefStroke& s : r.strokes)
      strokes.push_back({{"mm", s.mm}, {"px", Points(s.points)}});
    list.push_back(
        {{"view", ViewName(r.view)}, {"region", Points(r.region)}, {"strokes", strokes}});
  }
  const nlohmann::json j{
      {"description",
       "Surface edits of the operator editor, replayed in order on the head after the photo "
       "path (pixels of the normalized photos; mm: + pulls out, - pushes in)."},
      {"reliefs", list}};
  return j.dump(1) + "\n";
}

Status WriteEditsJson(const std::string& path, const std::vector<ReliefEdit>& reliefs) {
  return WriteTextFileAtomically(path, EditsJson(reliefs));
}

Status ReadEditsJson(const std::string& path, std::vector<ReliefEdit>* reliefs) {
  nlohmann::json j;
  if (Status s = ReadJsonFile(path, &j); !s.ok()) return s;
  std::vector<ReliefEdit> out;
  try {
    for (const auto& r : j.at("reliefs")) {
      const std::string what = path + ": relief " + std::to_string(out.size() + 1);
      ReliefEdit e;
      const std::string view = r.at("view");
      if (!ParseView(view, &e.view) || (e.view != View::kFront && e.view != View::kSide))
        return Status::InputError(what + ": the view must be front or side, not '" + view + "'");
      Status s = ReadPoints(r.at("region"), what, &e.region);
      if (!s.ok()) return s;
      if (e.region.size() < 3) return Status::InputError(what + ": the region needs 3 points");
      for (const auto& st : r.at("strokes")) {
        ReliefStroke k;
        k.mm = st.at("mm");
        if (!std::isfinite(k.mm)) return Status::InputError(what + ": a height is not finite");
        if (!(s = ReadPoints(st.at("px"), what, &k.points)).ok()) return s;
        if (k.points.empty()) return Status::InputError(what + ": a stroke has no points");
        e.strokes.push_back(std::move(k));
      }
      out.push_back(std::move(e));
    }
  } catch (const nlohmann::json::exception& e) {
    return Status::InputError(path + ": not a headclone edits file: " + e.what());
  }
  *reliefs = std::move(out);
  return Status::Ok();
}

}  // namespace headclone
