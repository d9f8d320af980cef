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

// The view of entry `what`: front or side.
Status ReadView(const nlohmann::json& j, const std::string& what, View* view) {
  const std::string name = j.at("view");
  if (!ParseView(name, view) || (*view != View::kFront && *view != View::kSide))
    return Status::InputError(what + ": the view must be front or side, not '" + name + "'");
  return Status::Ok();
}

// An outline of entry `what` (3 points at least).
Status ReadOutline(const nlohmann::json& j, const std::string& what,
                   std::vector<Eigen::Vector2d>* out) {
  if (Status s = ReadPoints(j, what, out); !s.ok()) return s;
  if (out->size() < 3) return Status::InputError(what + ": an outline needs 3 points");
  return Status::Ok();
}

// A profile of entry `what`, checked as the inflation checks it.
Status ReadProfile(const nlohmann::json& j, const std::string& what, InflationProfile* profile) {
  if (Status s = ReadPoints(j, what, &profile->points); !s.ok()) return s;
  if (Status s = CheckProfile(*profile, InflationOptions()); !s.ok())
    return Status::InputError(what + ": " + s.message());
  return Status::Ok();
}

Status ReadInflation(const nlohmann::json& j, const std::string& what, InflationEdit* e) {
  Status s = ReadView(j, what, &e->view);
  if (s.ok()) s = ReadOutline(j.at("silhouette"), what, &e->shape.silhouette);
  if (s.ok()) s = ReadProfile(j.at("profile"), what, &e->shape.profile);
  for (const auto& l : j.at("local")) {
    if (!s.ok()) break;
    LocalProfile p;
    s = ReadOutline(l.at("region"), what, &p.region);
    if (s.ok()) s = ReadProfile(l.at("profile"), what, &p.profile);
    e->shape.local.push_back(std::move(p));
  }
  return s;
}

Status ReadRelief(const nlohmann::json& r, const std::string& what, ReliefEdit* e) {
  Status s = ReadView(r, what, &e->view);
  if (s.ok()) s = ReadOutline(r.at("region"), what, &e->region);
  if (!s.ok()) return s;
  for (const auto& st : r.at("strokes")) {
    ReliefStroke k;
    k.mm = st.at("mm");
    if (!std::isfinite(k.mm)) return Status::InputError(what + ": a height is not finite");
    if (!(s = ReadPoints(st.at("px"), what, &k.points)).ok()) return s;
    if (k.points.empty()) return Status::InputError(what + ": a stroke has no points");
    e->strokes.push_back(std::move(k));
  }
  return Status::Ok();
}

Status ReadCrossSketch(const nlohmann::json& j, const std::string& what, CrossSketchEdit* e) {
  if (Status s = ReadView(j, what, &e->view); !s.ok()) return s;
  for (const auto& st : j.at("strokes")) {
    std::vector<Eigen::Vector2d> p;
    if (Status s = ReadPoints(st, what, &p); !s.ok()) return s;
    if (p.size() < 2) return Status::InputError(what + ": a stroke needs 2 points");
    e->strokes.push_back(std::move(p));
  }
  return Status::Ok();
}

}  // namespace

std::string EditsJson(const SurfaceEdits& edits) {
  nlohmann::json inflations = nlohmann::json::array();
  for (const InflationEdit& e : edits.inflations) {
    nlohmann::json local = nlohmann::json::array();
    for (const LocalProfile& l : e.shape.local)
      local.push_back({{"region", Points(l.region)}, {"profile", Points(l.profile.points)}});
    inflations.push_back({{"view", ViewName(e.view)},
                          {"silhouette", Points(e.shape.silhouette)},
                          {"profile", Points(e.shape.profile.points)},
                          {"local", local}});
  }
  nlohmann::json reliefs = nlohmann::json::array();
  for (const ReliefEdit& r : edits.reliefs) {
    nlohmann::json strokes = nlohmann::json::array();
    for (const ReliefStroke& s : r.strokes)
      strokes.push_back({{"mm", s.mm}, {"px", Points(s.points)}});
    reliefs.push_back(
        {{"view", ViewName(r.view)}, {"region", Points(r.region)}, {"strokes", strokes}});
  }
  nlohmann::json cross = nlohmann::json::array();
  for (const CrossSketchEdit& c : edits.cross_sketches) {
    nlohmann::json strokes = nlohmann::json::array();
    for (const auto& st : c.strokes) strokes.push_back(Points(st));
    cross.push_back({{"view", ViewName(c.view)}, {"strokes", strokes}});
  }
  const nlohmann::json j{
      {"description",
       "Surface edits of the operator editor, replayed on the head after the photo path: the "
       "inflations, then the cross sketches, then the reliefs, each in order (pixels of the "
       "normalized photos; cross sketches: hatching strokes in drawing order; profiles: "
       "[s, height], s from a chord's middle 0 to its end 1, [] the round one; relief mm: + pulls "
       "out, - pushes in)."},
      {"inflations", inflations},
      {"cross_sketches", cross},
      {"reliefs", reliefs}};
  return j.dump(1) + "\n";
}

Status WriteEditsJson(const std::string& path, const SurfaceEdits& edits) {
  return WriteTextFileAtomically(path, EditsJson(edits));
}

Status ReadEditsJson(const std::string& path, SurfaceEdits* edits) {
  nlohmann::json j;
  if (Status s = ReadJsonFile(path, &j); !s.ok()) return s;
  SurfaceEdits out;
  try {
    if (j.contains("inflations")) {
      for (const auto& e : j.at("inflations")) {
        InflationEdit f;
        const std::string what = path + ": inflation " + std::to_string(out.inflations.size() + 1);
        if (Status s = ReadInflation(e, what, &f); !s.ok()) return s;
        out.inflations.push_back(std::move(f));
      }
    }
    if (j.contains("cross_sketches")) {
      for (const auto& c : j.at("cross_sketches")) {
        CrossSketchEdit e;
        const std::string what =
            path + ": cross sketch " + std::to_string(out.cross_sketches.size() + 1);
        if (Status s = ReadCrossSketch(c, what, &e); !s.ok()) return s;
        out.cross_sketches.push_back(std::move(e));
      }
    }
    for (const auto& r : j.at("reliefs")) {
      ReliefEdit e;
      const std::string what = path + ": relief " + std::to_string(out.reliefs.size() + 1);
      if (Status s = ReadRelief(r, what, &e); !s.ok()) return s;
      out.reliefs.push_back(std::move(e));
    }
  } catch (const nlohmann::json::exception& e) {
    return Status::InputError(path + ": not a headclone edits file: " + e.what());
  }
  *edits = std::move(out);
  return Status::Ok();
}

}  // namespace headclone
