#include "editor/editor_window.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>

namespace headclone {

Eigen::Vector2d EditorLayout::ToScreen(View view, const Eigen::Vector2d& px) const {
  return view == View::kSide ? Eigen::Vector2d(side_origin + side_scale * px)
                             : Eigen::Vector2d(front_origin + front_scale * px);
}

Eigen::Vector2d EditorLayout::ToPhoto(View view, const Eigen::Vector2d& screen) const {
  return view == View::kSide ? Eigen::Vector2d((screen - side_origin) / side_scale)
                             : Eigen::Vector2d((screen - front_origin) / front_scale);
}

EditorLayout MakeEditorLayout(int width, int height, int front_width, int front_height,
                              int side_width, int side_height, const PhotoZoom& front_zoom,
                              const PhotoZoom& side_zoom) {
  EditorLayout l;
  const bool side = side_width > 0 && side_height > 0;
  const double h = std::max(1, height - kEditorStatusHeight);
  const double column = width / (side ? 3.0 : 2.0);
  l.front = {0, 0, column, h};
  l.side = side ? EditorLayout::Panel{column, 0, column, h} : EditorLayout::Panel{column, 0, 0, h};
  l.head = {side ? 2 * column : column, 0, width - (side ? 2 * column : column), h};
  auto fit = [](const EditorLayout::Panel& p, int w, int hh, const PhotoZoom& z, double* scale,
                Eigen::Vector2d* origin) {
    if (w <= 0 || hh <= 0) return;
    *scale = std::min(p.w / w, p.h / hh) * z.zoom;
    const Eigen::Vector2d c = z.center.x() < 0 ? Eigen::Vector2d(w / 2.0, hh / 2.0) : z.center;
    *origin = Eigen::Vector2d(p.x + p.w / 2, p.y + p.h / 2) - *scale * c;
  };
  fit(l.front, front_width, front_height, front_zoom, &l.front_scale, &l.front_origin);
  fit(l.side, side_width, side_height, side_zoom, &l.side_scale, &l.side_origin);
  return l;
}

Status ReadEditorScript(const std::string& path, std::vector<ScriptEvent>* out) {
  std::ifstream in(path);
  if (!in) return Status::InputError(path + ": cannot open the script");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    return Status::InputError(path + ": not JSON: " + e.what());
  }
  if (!j.is_array()) return Status::InputError(path + ": a script is a JSON array of events");
  std::vector<ScriptEvent> events;
  auto button = [](const std::string& b) {
    return b == "left" ? 0 : b == "right" ? 1 : b == "middle" ? 2 : -1;
  };
  for (size_t i = 0; i < j.size(); ++i) {
    const auto& e = j[i];
    const std::string where = path + ": event " + std::to_string(i) + ": ";
    try {
      ScriptEvent ev;
      ev.frame = e.at("frame").get<int>();
      if (ev.frame < 0 || (!events.empty() && ev.frame < events.back().frame))
        return Status::InputError(where + "frames must not decrease");
      if (e.contains("mouse")) {
        ev.kind = ScriptEvent::Kind::kMouse;
        ev.position = {e["mouse"].at(0).get<double>(), e["mouse"].at(1).get<double>()};
      } else if (e.contains("press") || e.contains("release")) {
        ev.kind = e.contains("press") ? ScriptEvent::Kind::kPress : ScriptEvent::Kind::kRelease;
        ev.button = button(e.contains("press") ? e["press"] : e["release"]);
        if (ev.button < 0) return Status::InputError(where + "buttons are left, right or middle");
      } else if (e.contains("key")) {
        ev.kind = ScriptEvent::Kind::kKey;
        const std::string k = e["key"];
        if (k.size() == 1 && std::isalpha(static_cast<unsigned char>(k[0])))
          ev.key = std::toupper(static_cast<unsigned char>(k[0]));
        else if (k == "Escape")
          ev.key = ScriptEvent::kEscape;
        else if (k == "Space")
          ev.key = ' ';
        else
          return Status::InputError(where + "keys are letters, Escape or Space");
        ev.ctrl = e.value("ctrl", false);
        ev.shift = e.value("shift", false);
      } else if (e.contains("wheel")) {
        ev.kind = ScriptEvent::Kind::kWheel;
        ev.wheel = e["wheel"].get<double>();
      } else {
        return Status::InputError(where + "needs mouse, press, release, key or wheel");
      }
      events.push_back(ev);
    } catch (const nlohmann::json::exception& ex) {
      return Status::InputError(where + ex.what());
    }
  }
  *out = std::move(events);
  return Status::Ok();
}

}  // namespace headclone
