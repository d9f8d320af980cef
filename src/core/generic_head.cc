#include "core/generic_head.h"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/data_folder.h"
#include "core/json_file.h"
#include "core/mesh_io.h"

namespace headclone {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double Round3(double v) { return std::round(v * 1000.0) / 1000.0 + 0.0; }  // + 0.0: no "-0"

json Vec(const Eigen::Vector3d& v) { return {Round3(v.x()), Round3(v.y()), Round3(v.z())}; }
Eigen::Vector3d ToVec(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

// Table rows on one line each: an object or array whose members are all scalars (or vectors of
// at most three numbers) prints on one line; anything containing more structure is indented.
// This keeps the files readable and their diffs small.
bool IsRow(const json& j) {
  if (!(j.is_object() || j.is_array())) return true;
  for (const auto& c : j) {
    if (c.is_object()) return false;
    if (c.is_array() && (c.size() > 3 || !IsRow(c))) return false;
  }
  return true;
}

void Dump(const json& j, int level, std::string* out) {
  if (IsRow(j) || j.empty()) {
    *out += j.dump();
    return;
  }
  const std::string pad(2 * level, ' '), pad_in(2 * (level + 1), ' ');
  const bool obj = j.is_object();
  *out += obj ? "{\n" : "[\n";
  size_t i = 0;
  for (auto it = j.begin(); it != j.end(); ++it, ++i) {
    *out += pad_in;
    if (obj) *out += json(it.key()).dump() + ": ";
    Dump(*it, level + 1, out);
    *out += i + 1 < j.size() ? ",\n" : "\n";
  }
  *out += pad + (obj ? "}" : "]");
}

std::string DumpTable(const json& j) {
  std::string s;
  Dump(j, 0, &s);
  return s + "\n";
}

FeatureView ParseView(const std::string& s) {
  if (s == "side") return FeatureView::kSide;
  if (s == "both") return FeatureView::kBoth;
  return FeatureView::kFront;
}

// ------------------------------------------------------------------ the tables as JSON

json FeaturePointsTable(const GenericHead& head) {
  json points = json::array();
  for (const auto& p : head.points) {
    points.push_back({{"name", p.name},
                      {"group", p.group},
                      {"view", FeatureViewName(p.view)},
                      {"front", p.front_coords},
                      {"side", p.side_coords},
                      {"fdp", p.fdp},
                      {"mirror", p.mirror},
                      {"vertex", p.vertex},
                      {"part", p.part}});
  }
  return json{{"description",
               "Feature points of the generic head: name, group, view that sees it, "
               "coordinates each view gives, MPEG-4 FDP, mirror partner, bound vertex."},
              {"points", points}};
}

json WireframeJson(const Wireframe& w) {
  json contours = json::array();
  for (const auto& c : w.contours)
    contours.push_back({{"name", c.name}, {"closed", c.closed}, {"nodes", c.nodes}});
  return json{{"view", w.view}, {"contours", contours}};
}

json WireframesTable(const GenericHead& head) {
  return json{{"description",
               "Front wireframe in (x, y); side wireframe in (z, y) seen from the subject's "
               "left. Each node is a feature point; node order is fixed."},
              {"front", WireframeJson(head.front)},
              {"side", WireframeJson(head.side)}};
}

// One MPA: a 'displace' one's region as [vertex, dx, dy, dz] rows, a 'rotate' one's rotations.
json MpaJson(const Mpa& m) {
  json j{{"name", m.name},
         {"description", m.description},
         {"range", {m.min, m.max}},
         {"kind", m.kind},
         {"driver", m.driver}};
  if (m.kind == "displace") {
    json region = json::array();
    for (size_t i = 0; i < m.vertices.size(); ++i) {
      region.push_back({m.vertices[i], Round3(m.displacements[i].x()),
                        Round3(m.displacements[i].y()), Round3(m.displacements[i].z())});
    }
    j["region"] = region;
  } else {
    json rotations = json::array();
    for (const auto& r : m.rotations) {
      json region = json::array();
      for (size_t i = 0; i < r.vertices.size(); ++i)
        region.push_back({r.vertices[i], Round3(r.weights[i])});
      rotations.push_back({{"pivot", Vec(r.pivot)},
                           {"axis", Vec(r.axis)},
                           {"angle_degrees", Round3(r.angle_degrees)},
                           {"region", region}});
    }
    j["rotations"] = rotations;
  }
  return j;
}

json AnimationTable(const GenericHead& head) {
  json mpas = json::array();
  for (const auto& m : head.mpas) mpas.push_back(MpaJson(m));
  json faps = json::array();
  for (const auto& f : head.fap_mappings) {
    faps.push_back({{"fap", f.fap},
                    {"name", f.fap_name},
                    {"mpa", f.mpa},
                    {"point", f.point},
                    {"axis", f.axis},
                    {"fapu", f.fapu},
                    {"weight", Round3(f.weight)}});
  }
  json fapu = json::object();
  for (const auto& [k, v] : head.fapu0) fapu[k] = Round3(v);
  return json{
      {"description",
       "Pseudo-muscle structure: Minimum Perceptible Actions (region = [vertex, dx, dy, dz] "
       "in mm at "
       "intensity 1 for 'displace'; rotations of [vertex, weight] about pivot/axis by "
       "weight * intensity * angle for 'rotate'), the MPEG-4 FAP -> MPA mapping "
       "(intensity = weight * FAP * FAPU / g, g the point's motion at intensity 1) and the "
       "neutral FAPU distances in mm."},
      {"fapu0", fapu},
      {"mpas", mpas},
      {"fap_mappings", faps}};
}

// ------------------------------------------------------------------ the tables read back
// Each reader throws json::exception on a missing or mistyped member (LoadGenericHead names the
// folder) and returns an input error naming the file on a reference that does not resolve.

// feature_points.json: every point bound to a vertex of `mesh`, names unique, mirrors named points.
Status ReadFeaturePoints(const json& fp, const std::string& fp_path, const Mesh& mesh,
                         std::vector<FeaturePoint>* points, std::set<std::string>* names) {
  for (const auto& p : fp.at("points")) {
    FeaturePoint q;
    q.name = p.at("name");
    q.group = p.at("group");
    q.view = ParseView(p.at("view"));
    q.front_coords = p.at("front");
    q.side_coords = p.at("side");
    q.fdp = p.at("fdp");
    q.mirror = p.at("mirror");
    q.vertex = p.at("vertex");
    q.part = p.at("part");
    if (q.vertex < 0 || q.vertex >= mesh.num_vertices()) {
      return Status::InputError(fp_path + ": point '" + q.name + "' is bound to a missing vertex");
    }
    if (!names->insert(q.name).second)
      return Status::InputError(fp_path + ": duplicate point '" + q.name + "'");
    points->push_back(q);
  }
  for (const auto& p : *points) {
    if (!p.mirror.empty() && !names->count(p.mirror)) {
      return Status::InputError(fp_path + ": mirror '" + p.mirror + "' of '" + p.name +
                                "' is not a point");
    }
  }
  return Status::Ok();
}

// One wireframe of wireframes.json: every contour node a feature point.
Status ReadWireframe(const json& j, const std::string& wf_path, const std::set<std::string>& names,
                     Wireframe* w) {
  w->view = j.at("view");
  for (const auto& c : j.at("contours")) {
    Contour k;
    k.name = c.at("name");
    k.closed = c.at("closed");
    k.nodes = c.at("nodes").get<std::vector<std::string>>();
    for (const auto& n : k.nodes)
      if (!names.count(n))
        return Status::InputError(wf_path + ": contour '" + k.name + "' names unknown point '" + n +
                                  "'");
    w->contours.push_back(k);
  }
  return Status::Ok();
}

// One MPA of animation.json: a known kind, every vertex of the mesh (a StatusError otherwise), its
// driver a feature point.
Status ReadMpa(const json& j, const std::string& an_path, const Mesh& mesh,
               const std::set<std::string>& names, Mpa* mpa) {
  Mpa& m = *mpa;
  m.name = j.at("name");
  m.description = j.at("description");
  m.min = j.at("range").at(0);
  m.max = j.at("range").at(1);
  m.kind = j.at("kind");
  m.driver = j.at("driver");
  auto check_vertex = [&](int v) {
    if (v < 0 || v >= mesh.num_vertices()) {
      throw StatusError{
          Status::InputError(an_path + ": MPA '" + m.name + "' moves a missing vertex")};
    }
  };
  if (m.kind == "displace") {
    for (const auto& r : j.at("region")) {
      check_vertex(r.at(0));
      m.vertices.push_back(r.at(0));
      m.displacements.emplace_back(r.at(1), r.at(2), r.at(3));
    }
  } else if (m.kind == "rotate") {
    for (const auto& g : j.at("rotations")) {
      MpaRotation rot;
      rot.pivot = ToVec(g.at("pivot"));
      rot.axis = ToVec(g.at("axis")).normalized();
      rot.angle_degrees = g.at("angle_degrees");
      for (const auto& r : g.at("region")) {
        check_vertex(r.at(0));
        rot.vertices.push_back(r.at(0));
        rot.weights.push_back(r.at(1));
      }
      m.rotations.push_back(std::move(rot));
    }
  } else {
    return Status::InputError(an_path + ": MPA '" + m.name + "' has unknown kind '" + m.kind + "'");
  }
  if (!m.driver.empty() && !names.count(m.driver))
    return Status::InputError(an_path + ": MPA '" + m.name + "' driver is not a point");
  return Status::Ok();
}

// The FAP -> MPA mappings of animation.json: each names a feature point and a read MPA.
Status ReadFapMappings(const json& an, const std::string& an_path,
                       const std::set<std::string>& names, const std::set<std::string>& mpa_names,
                       std::vector<FapMapping>* mappings) {
  for (const auto& j : an.at("fap_mappings")) {
    FapMapping f;
    f.fap = j.at("fap");
    f.fap_name = j.at("name");
    f.mpa = j.at("mpa");
    f.point = j.at("point");
    f.axis = j.at("axis");
    f.fapu = j.at("fapu");
    f.weight = j.at("weight");
    if (!names.count(f.point))
      return Status::InputError(an_path + ": FAP " + std::to_string(f.fap) +
                                " names unknown point '" + f.point + "'");
    if (!mpa_names.count(f.mpa))
      return Status::InputError(an_path + ": FAP " + std::to_string(f.fap) +
                                " maps to unknown MPA '" + f.mpa + "'");
    mappings->push_back(f);
  }
  return Status::Ok();
}

}  // namespace

std::string FeatureViewName(FeatureView v) {
  switch (v) {
    case FeatureView::kFront:
      return "front";
    case FeatureView::kSide:
      return "side";
    case FeatureView::kBoth:
      return "both";
  }
  return "front";
}

int GenericHead::FindPoint(const std::string& name) const {
  for (size_t i = 0; i < points.size(); ++i)
    if (points[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string DefaultGenericModelsFolder() {
#ifdef HEADCLONE_GENERIC_MODELS_DIR
  const std::string compiled = HEADCLONE_GENERIC_MODELS_DIR;
#else
  const std::string compiled = "generic_models";
#endif
  return FindDataPath("HEADCLONE_GENERIC_MODELS", "generic_models", compiled);
}

Status WriteGenericHeadTables(const std::string& folder, const GenericHead& head) {
  Status s = WriteTextFileAtomically((fs::path(folder) / kFeaturePointsFile).string(),
                                     DumpTable(FeaturePointsTable(head)));
  if (!s.ok()) return s;
  s = WriteTextFileAtomically((fs::path(folder) / kWireframesFile).string(),
                              DumpTable(WireframesTable(head)));
  if (!s.ok()) return s;
  return WriteTextFileAtomically((fs::path(folder) / kAnimationFile).string(),
                                 DumpTable(AnimationTable(head)));
}

Status LoadGenericHead(const std::string& folder, GenericHead* head) {
  GenericHead h;
  const std::string mesh_path = (fs::path(folder) / kGenericMeshFile).string();
  Status s = ReadMesh(mesh_path, &h.mesh);
  if (!s.ok()) return s;
  json fp, wf, an;
  const std::string fp_path = (fs::path(folder) / kFeaturePointsFile).string();
  const std::string wf_path = (fs::path(folder) / kWireframesFile).string();
  const std::string an_path = (fs::path(folder) / kAnimationFile).string();
  if (!(s = ReadJsonFile(fp_path, &fp)).ok() || !(s = ReadJsonFile(wf_path, &wf)).ok() ||
      !(s = ReadJsonFile(an_path, &an)).ok()) {
    return s;
  }
  try {
    std::set<std::string> names;
    if (!(s = ReadFeaturePoints(fp, fp_path, h.mesh, &h.points, &names)).ok()) return s;
    if (!(s = ReadWireframe(wf.at("front"), wf_path, names, &h.front)).ok() ||
        !(s = ReadWireframe(wf.at("side"), wf_path, names, &h.side)).ok())
      return s;
    for (const auto& [k, v] : an.at("fapu0").items()) h.fapu0[k] = v.get<double>();
    std::set<std::string> mpa_names;
    for (const auto& j : an.at("mpas")) {
      Mpa m;
      if (!(s = ReadMpa(j, an_path, h.mesh, names, &m)).ok()) return s;
      mpa_names.insert(m.name);
      h.mpas.push_back(std::move(m));
    }
    if (!(s = ReadFapMappings(an, an_path, names, mpa_names, &h.fap_mappings)).ok()) return s;
  } catch (const json::exception& e) {
    return Status::InputError(folder + ": malformed generic-head table: " + e.what());
  } catch (const StatusError& e) {
    return e.status;
  }
  *head = std::move(h);
  return Status::Ok();
}

}  // namespace headclone
