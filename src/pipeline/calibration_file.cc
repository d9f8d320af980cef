#include "pipeline/calibration_file.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/data_folder.h"

namespace headclone {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "headclone detection calibration";
constexpr int kVersion = 2;  // 2: the frames' corrections (pixel_frame.h)

// FNV-1a, 64 bits: over the bytes of the values added, each array preceded by its sizes.
class Fnv1a {
 public:
  void Bytes(const void* data, size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) hash_ = (hash_ ^ b[i]) * 0x100000001b3ull;
  }
  template <class T>
  void Value(const T& v) {
    Bytes(&v, sizeof v);
  }
  void String(const std::string& s) {
    Value(s.size());
    Bytes(s.data(), s.size());
  }
  template <class Matrix>
  void Array(const Matrix& m) {
    Value(static_cast<int64_t>(m.rows()));
    Value(static_cast<int64_t>(m.cols()));
    Bytes(m.data(), sizeof(typename Matrix::Scalar) * m.size());
  }
  std::string Hex() const {
    char s[17];
    std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(hash_));
    return s;
  }

 private:
  uint64_t hash_ = 0xcbf29ce484222325ull;
};

// A model file as the key counts it: its name and its size in bytes (-1: not there).
json ModelFile(const std::string& path) {
  std::error_code ec;
  const auto bytes = path.empty() ? std::uintmax_t(-1) : fs::file_size(path, ec);
  return {{"name", fs::path(path).filename().string()},
          {"bytes", ec || path.empty() ? int64_t(-1) : static_cast<int64_t>(bytes)}};
}

json Pair(const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); }

json Correction(const FrameCorrection& c) {
  return json::array({c.scale, c.offset_mm.x(), c.offset_mm.y()});
}

FrameCorrection ReadCorrection(const json& j) {
  FrameCorrection c;
  c.scale = j.at(0).get<double>();
  c.offset_mm = {j.at(1).get<double>(), j.at(2).get<double>()};
  return c;
}

bool Finite(const PhotoCalibration& c) {
  if (!std::isfinite(c.yaw_bias_degrees)) return false;
  for (const FrameCorrection* f : {&c.front_frame, &c.side_frame})
    if (!std::isfinite(f->scale) || !f->offset_mm.allFinite() || !(f->scale > -0.5)) return false;
  for (const auto& [mark, bias] : c.normalize.side_height_bias_mm)
    if (!std::isfinite(bias)) return false;
  for (const auto* points : {&c.detection.front, &c.detection.side})
    for (const Eigen::Vector2d& v : *points)
      if (!v.allFinite()) return false;
  return true;
}

// One entry of "calibrations" read into *c; false when its points are not `head`'s.
bool ReadEntry(const json& e, const GenericHead& head, PhotoCalibration* c) {
  const json& points = e.at("points");
  if (points.size() != head.points.size()) return false;
  PhotoCalibration r;
  r.yaw_bias_degrees = e.at("yaw_bias_degrees").get<double>();
  r.front_frame = ReadCorrection(e.at("front_frame"));
  r.side_frame = ReadCorrection(e.at("side_frame"));
  for (const auto& [mark, bias] : e.at("side_height_bias_mm").items())
    r.normalize.side_height_bias_mm[mark] = bias.get<double>();
  for (size_t i = 0; i < points.size(); ++i) {
    const json& p = points[i];
    if (p.at("name").get<std::string>() != head.points[i].name) return false;
    const json &f = p.at("front"), &s = p.at("side");
    r.detection.front.emplace_back(f.at(0).get<double>(), f.at(1).get<double>());
    r.detection.side.emplace_back(s.at(0).get<double>(), s.at(1).get<double>());
  }
  *c = std::move(r);
  return true;
}

}  // namespace

std::string DefaultCalibrationFile() {
  return FindDataPath(nullptr, "models/detection_calibration.json", HEADCLONE_CALIBRATION_FILE);
}

std::string GenericHeadFingerprint(const GenericHead& head) {
  Fnv1a h;
  const Mesh& m = head.mesh;
  h.Array(m.V);
  h.Array(m.F);
  h.Array(m.UV);
  h.Array(m.FUV);
  h.Array(m.N);
  h.Array(m.C);
  h.Array(m.face_part);
  h.Value(m.materials.size());
  for (const Material& mat : m.materials) {
    h.String(mat.name);
    h.Array(mat.base_color);
    h.Value(mat.texture.width);
    h.Value(mat.texture.height);
    h.Value(mat.texture.channels);
    h.Bytes(mat.texture.pixels.data(), sizeof(float) * mat.texture.pixels.size());
  }
  h.Value(m.parts.size());
  for (const Part& p : m.parts) {
    h.String(p.name);
    h.Value(p.material);
  }
  h.Value(head.points.size());
  for (const FeaturePoint& p : head.points) {
    for (const std::string* s :
         {&p.name, &p.group, &p.front_coords, &p.side_coords, &p.fdp, &p.mirror, &p.part})
      h.String(*s);
    h.Value(p.view);
    h.Value(p.vertex);
  }
  for (const Wireframe* w : {&head.front, &head.side}) {
    h.String(w->view);
    h.Value(w->contours.size());
    for (const Contour& c : w->contours) {
      h.String(c.name);
      h.Value(c.closed);
      h.Value(c.nodes.size());
      for (const std::string& n : c.nodes) h.String(n);
    }
  }
  return h.Hex();
}

std::string CalibrationKey(const std::string& renderer_name, const NormalizeOptions& n,
                           const FeatureDetectionOptions& f) {
  // Every field but require_side (calibration_file.h says why). A field added to either options
  // struct belongs here when it can change what the generic head's photos measure.
  const SnakeOptions& s = f.snake;
  const json key = {{"renderer", renderer_name},
                    {"normalize",
                     {{"landmark_model", ModelFile(n.landmark_model)},
                      {"face_detector", ModelFile(n.face_detector)},
                      {"profile_cascade", ModelFile(n.profile_cascade)},
                      {"profile_detector", n.profile_detector},
                      {"background_threshold", n.background_threshold},
                      {"roll_correction_degrees", n.roll_correction_degrees},
                      {"pitch_correction_degrees", n.pitch_correction_degrees},
                      {"max_photo_side", n.max_photo_side}}},
                    {"features",
                     {{"snakes", f.snakes},
                      {"snake_max_offset_mm", f.snake_max_offset_mm},
                      {"snake_min_edge", f.snake_min_edge},
                      {"snake",
                       {{"alpha", s.alpha},
                        {"beta", s.beta},
                        {"gamma", s.gamma},
                        {"kappa", s.kappa},
                        {"max_iterations", s.max_iterations},
                        {"max_move", s.max_move},
                        {"convergence", s.convergence},
                        {"keep_shape", s.keep_shape},
                        {"max_offset", s.max_offset},
                        {"edge_quantile", s.edge_quantile}}}}}};
  return key.dump();
}

Status WriteCalibrationFile(const std::string& path, const GenericHead& head,
                            const std::vector<CalibrationEntry>& entries) {
  json calibrations = json::array();
  for (const CalibrationEntry& e : entries) {
    const PhotoCalibration& c = e.calibration;
    if (c.detection.front.size() != head.points.size() ||
        c.detection.side.size() != head.points.size()) {
      return Status::InvalidArgument(path + ": a calibration's point count is not the head's");
    }
    if (!Finite(c)) return Status::InvalidArgument(path + ": a calibration is not finite");
    json points = json::array();
    for (size_t i = 0; i < head.points.size(); ++i) {
      points.push_back({{"name", head.points[i].name},
                        {"front", Pair(c.detection.front[i])},
                        {"side", Pair(c.detection.side[i])}});
    }
    calibrations.push_back({{"key", json::parse(e.key)},
                            {"yaw_bias_degrees", c.yaw_bias_degrees},
                            {"front_frame", Correction(c.front_frame)},
                            {"side_frame", Correction(c.side_frame)},
                            {"side_height_bias_mm", c.normalize.side_height_bias_mm},
                            {"points", std::move(points)}});
  }
  const json j = {{"format", kFormat},
                  {"version", kVersion},
                  {"generic_head", GenericHeadFingerprint(head)},
                  {"calibrations", std::move(calibrations)}};
  return WriteTextFileAtomically(path, j.dump(1) + "\n");
}

Status ReadCalibrationFile(const std::string& path, const GenericHead& head, const std::string& key,
                           PhotoCalibration* calibration, bool* found) {
  *found = false;
  std::ifstream in(path);
  if (!in) return Status::InputError(path + ": cannot open");
  try {
    const json j = json::parse(in);
    if (j.at("format") != kFormat || j.at("version") != kVersion) {
      return Status::InputError(path + ": not a version " + std::to_string(kVersion) + " " +
                                kFormat + " file");
    }
    if (j.at("generic_head") != GenericHeadFingerprint(head))
      return Status::InputError(path + ": made for another generic head");
    const json wanted = json::parse(key);
    for (const json& e : j.at("calibrations")) {
      if (e.at("key") != wanted) continue;
      if (!ReadEntry(e, head, calibration))
        return Status::InputError(path + ": its points are not the generic head's");
      *found = true;
      return Status::Ok();
    }
  } catch (const json::exception& e) {
    return Status::InputError(path + ": malformed: " + e.what());
  }
  return Status::Ok();
}

}  // namespace headclone
