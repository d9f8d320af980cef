// features.json: the detected points as `headclone photos` writes them, read back (possibly
// edited by an operator).
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/json_file.h"
#include "features/photo_features.h"

namespace headclone {

Eigen::Vector2d RoundFeaturePixel(const Eigen::Vector2d& p) {
  return {std::round(p.x() * 100) / 100, std::round(p.y() * 100) / 100};
}

void RoundFeaturePixels(DetectedFeatures* f) {
  for (DetectedPoint& d : f->points) {
    d.front.px = RoundFeaturePixel(d.front.px);
    d.side.px = RoundFeaturePixel(d.side.px);
  }
}

// No photo is a million pixels across (ImageReadOptions allows 100 megapixels).
constexpr double kMaxFeaturePixel = 1e6;

Status ReadFeaturesJson(const std::string& path, const GenericHead& head, DetectedFeatures* out) {
  nlohmann::json j;
  if (Status s = ReadJsonFile(path, &j); !s.ok()) return s;
  DetectedFeatures r;
  r.points.assign(head.points.size(), {});
  std::vector<char> seen(head.points.size(), 0);
  try {
    for (const auto& p : j.at("points")) {
      const std::string name = p.at("name");
      const int i = head.FindPoint(name);
      if (i < 0) return Status::InputError(path + ": unknown feature point '" + name + "'");
      if (seen[i]) return Status::InputError(path + ": feature point '" + name + "' appears twice");
      seen[i] = 1;
      DetectedPoint& d = r.points[i];
      auto view = [&](const char* key, ViewPoint* out) -> Status {
        if (!p.contains(key)) return Status::Ok();
        const auto& v = p.at(key);
        const double x = v.at("px").at(0), y = v.at("px").at(1);
        if (!std::isfinite(x) || !std::isfinite(y)) {
          return Status::InputError(path + ": point '" + name + "' has a non-finite " + key +
                                    " position");
        }
        if (std::abs(x) > kMaxFeaturePixel || std::abs(y) > kMaxFeaturePixel) {
          return Status::InputError(path + ": point '" + name + "' has a " + key +
                                    " position beyond any photo (" + std::to_string(x) + ", " +
                                    std::to_string(y) + ")");
        }
        out->seen = true;
        out->px = {x, y};
        out->confidence = v.value("confidence", 1.0);
        out->anchored = v.value("anchored", false);
        const std::string source = v.value("source", std::string("operator"));
        if (!ParsePointSource(source, &out->source)) {
          return Status::InputError(path + ": point '" + name + "' has an unknown " + key +
                                    " source '" + source + "'");
        }
        return Status::Ok();
      };
      Status s = view("front", &d.front);
      if (s.ok()) s = view("side", &d.side);
      if (!s.ok()) return s;
    }
  } catch (const nlohmann::json::exception& e) {
    return Status::InputError(path + ": not a headclone features file: " + e.what());
  }
  for (size_t i = 0; i < seen.size(); ++i)
    if (!seen[i])
      return Status::InputError(path + ": feature point '" + head.points[i].name + "' is missing");
  *out = std::move(r);
  return Status::Ok();
}

}  // namespace headclone
