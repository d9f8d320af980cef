#include "editor/editor_window.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>

#include "core/image.h"
#include "render/mesh_drawer.h"
#include "render/offscreen_renderer.h"
#include "viewer/imgui_window.h"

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
          ev.key = GLFW_KEY_A + (std::toupper(static_cast<unsigned char>(k[0])) - 'A');
        else if (k == "Escape")
          ev.key = GLFW_KEY_ESCAPE;
        else if (k == "Space")
          ev.key = GLFW_KEY_SPACE;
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

namespace {

GLuint UploadPhoto(const Image& img) {
  std::vector<unsigned char> px(static_cast<size_t>(img.width) * img.height * 3);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c)
        px[(static_cast<size_t>(y) * img.width + x) * 3 + c] =
            ToByte(img.at(x, y, img.channels >= 3 ? c : 0));
  GLuint tex = 0;
  glGenTextures(1, &tex);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, img.width, img.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
               px.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  return tex;
}

ImVec2 Im(const Eigen::Vector2d& p) {
  return ImVec2(static_cast<float>(p.x()), static_cast<float>(p.y()));
}

/// Point colours: the operator's blue; detections from red (unsure) to green (sure); the
/// wireframe's predictions grey.
ImU32 PointColour(const std::string& source, double confidence) {
  if (OperatorSource(source)) return IM_COL32(40, 120, 255, 255);
  if (source == "wireframe") return IM_COL32(150, 150, 150, 255);
  const double c = std::clamp(confidence, 0.0, 1.0);
  return IM_COL32(static_cast<int>(255 * std::min(1.0, 2 * (1 - c))),
                  static_cast<int>(255 * std::min(1.0, 2 * c)), 40, 255);
}

/// One photo in its panel with the view's contours, points and the stroke being drawn.
void DrawPhotoPanel(ImDrawList* dl, const EditorLayout& layout, const EditSession& session, View v,
                    GLuint texture, const Image& img) {
  const EditorLayout::Panel& p = v == View::kSide ? layout.side : layout.front;
  dl->PushClipRect(ImVec2(p.x, p.y), ImVec2(p.x + p.w, p.y + p.h), false);
  dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(texture)),
               Im(layout.ToScreen(v, {0, 0})),
               Im(layout.ToScreen(v, {double(img.width), double(img.height)})));
  for (const Contour* c : session.Contours(v)) {
    std::vector<ImVec2> line;
    for (const std::string& n : c->nodes)
      line.push_back(Im(layout.ToScreen(v, session.Position({session.generic().FindPoint(n), v}))));
    dl->AddPolyline(line.data(), static_cast<int>(line.size()), IM_COL32(255, 230, 90, 200),
                    c->closed ? ImDrawFlags_Closed : 0, 1.5f);
  }
  for (int i = 0; i < static_cast<int>(session.features().points.size()); ++i) {
    const PointRef r{i, v};
    if (!session.Placed(r)) continue;
    const DetectedPoint& d = session.features().points[i];
    const Eigen::Vector2d q = layout.ToScreen(v, session.Position(r));
    const ImU32 col = PointColour(v == View::kSide ? d.side_source : d.front_source,
                                  v == View::kSide ? d.side_confidence : d.front_confidence);
    if (session.Pinned(r))
      dl->AddRectFilled(Im(q - Eigen::Vector2d(4, 4)), Im(q + Eigen::Vector2d(4, 4)), col);
    else
      dl->AddCircleFilled(Im(q), 3.5f, col);
    if (session.selected() == r) dl->AddCircle(Im(q), 8.f, IM_COL32(255, 255, 255, 255), 0, 2.f);
  }
  if (session.stroke().size() > 1 && session.pointer_view() == v) {
    std::vector<ImVec2> line;
    for (const auto& s : session.stroke()) line.push_back(Im(layout.ToScreen(v, s)));
    dl->AddPolyline(line.data(), static_cast<int>(line.size()), IM_COL32(40, 120, 255, 255), 0,
                    2.5f);
  }
  dl->PopClipRect();
}

constexpr const char* kHelp =
    "Photos\n"
    "  drag a point        move it (it becomes yours, pinned)\n"
    "  drag from a contour draw over it: the stretch between the\n"
    "   (Shift: from a point) stroke's ends follows the stroke\n"
    "  right click         pin / unpin the point\n"
    "  wheel, middle drag  zoom, pan\n"
    "Head\n"
    "  drag, wheel         orbit, zoom\n"
    "Keys\n"
    "  A  pin / unpin the selected point\n"
    "  R  rerun the snakes of its contour\n"
    "  Ctrl+Z undo   Ctrl+Y or Ctrl+Shift+Z redo\n"
    "  Ctrl+S save   F reset the views   H this help\n"
    "  Escape  select nothing\n"
    "Colours: blue yours, red..green the detector's\n"
    "confidence, grey predicted; squares are pinned.";

}  // namespace

bool EditorDisplayAvailable() {
  if (!glfwInit()) return false;
  glfwTerminate();
  return true;
}

Status RunEditor(EditSession* session, const EditorWindowOptions& options, EditorSummary* summary) {
  ReleaseOffscreenContext();  // the pipeline's calibration renderer left its context current
  GLFWwindow* window = nullptr;
  {
    const Status opened =
        OpenImGuiWindow("headclone edit", options.width, options.height, options.vsync, &window);
    if (!opened.ok()) return opened;
  }
  EditorSummary sum;
  Status status;
  {
    std::unique_ptr<MeshDrawer> drawer;
    status = MeshDrawer::Create(&drawer);
    const NormalizedPhotos& photos = session->photos();
    const GLuint front_tex = UploadPhoto(photos.front);
    const GLuint side_tex = photos.has_side ? UploadPhoto(photos.side) : 0;
    const int side_w = photos.has_side ? photos.side.width : 0,
              side_h = photos.has_side ? photos.side.height : 0;
    PhotoZoom zoom[2];
    constexpr double kYaw = 0.5, kZoom = 0.8;  // the head seen from three quarters, whole
    double yaw = kYaw, pitch = 0, head_zoom = kZoom;
    bool help = false;
    std::string message = "Drag a point, or draw over a contour. H: help.";
    auto say = [&](const std::string& m) {
      message = m;
      sum.messages.push_back(m);
    };
    // The head's rebuild and the save run on second threads.
    using Built = std::pair<Status, PhotoHead>;
    std::future<Built> building;
    int building_revision = -1;
    std::future<std::pair<Status, std::string>> saving;
    auto edit_seen = std::chrono::steady_clock::now();
    bool stale = false;
    // Scripted input state.
    size_t next_event = 0;
    Eigen::Vector2d script_mouse(-1, -1);
    bool script_buttons[3] = {false, false, false};
    const bool scripted = !options.script.empty();
    RenderOptions draw_options;
    draw_options.max_anisotropy = 1;
    int view_in_drag = -1;  // the panel a left drag started in: 0 front, 1 side, 2 head
    const auto start = std::chrono::steady_clock::now();
    int frames = 0;
    int last_revision = session->revision();
    while (status.ok() && !glfwWindowShouldClose(window)) {
      glfwPollEvents();
      const bool last_frame = options.max_frames > 0 && frames + 1 >= options.max_frames;
      // The head: take a finished rebuild; start one when the features moved on.
      auto take_build = [&](bool wait) {
        if (!building.valid()) return;
        if (!wait && building.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
          return;
        Built b = building.get();
        if (!b.first.ok()) {
          say("the head could not be rebuilt: " + b.first.message());
          return;
        }
        session->SetHead(std::move(b.second), building_revision);
        if (building_revision == session->revision() && stale) {
          sum.update_seconds.push_back(
              std::chrono::duration<double>(std::chrono::steady_clock::now() - edit_seen).count());
          stale = false;
        }
      };
      take_build(false);
      if (session->revision() != last_revision) {
        if (!stale) edit_seen = std::chrono::steady_clock::now();
        stale = true;
        ++sum.edits;
        last_revision = session->revision();
      }
      if (!building.valid() && session->head_revision() != session->revision()) {
        building_revision = session->revision();
        DetectedFeatures f = session->features();
        building = std::async(std::launch::async, [session, f = std::move(f)]() {
          Built b;
          b.first = session->BuildHead(f, &b.second);
          return b;
        });
      }
      if (saving.valid() &&
          (last_frame || saving.wait_for(std::chrono::seconds(0)) == std::future_status::ready)) {
        const auto [s, m] = saving.get();
        sum.last_save = s;
        if (s.ok()) ++sum.saves;
        say(s.ok() ? m : "save failed: " + s.message());
      }
      if (last_frame) {
        // A scripted run's last frame shows the head of the last edit.
        take_build(true);
        if (session->head_revision() != session->revision()) {
          const Status s = session->Rebuild();
          if (!s.ok()) say("the head could not be rebuilt: " + s.message());
          stale = false;
        }
      }

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGuiIO& io = ImGui::GetIO();
      if (scripted) {
        for (int k = 0; k < 512; ++k) io.KeysDown[k] = false;
        io.KeyCtrl = io.KeyShift = false;
        io.MouseWheel = 0;
        for (; next_event < options.script.size() && options.script[next_event].frame <= frames;
             ++next_event) {
          const ScriptEvent& e = options.script[next_event];
          switch (e.kind) {
            case ScriptEvent::Kind::kMouse:
              script_mouse = e.position;
              break;
            case ScriptEvent::Kind::kPress:
              script_buttons[e.button] = true;
              break;
            case ScriptEvent::Kind::kRelease:
              script_buttons[e.button] = false;
              break;
            case ScriptEvent::Kind::kKey:
              io.KeysDown[e.key] = true;
              io.KeyCtrl = e.ctrl;
              io.KeyShift = e.shift;
              break;
            case ScriptEvent::Kind::kWheel:
              io.MouseWheel += static_cast<float>(e.wheel);
              break;
          }
        }
        io.MousePos = Im(script_mouse);
        for (int b = 0; b < 3; ++b) io.MouseDown[b] = script_buttons[b];
      }
      ImGui::NewFrame();

      int w, h;
      glfwGetFramebufferSize(window, &w, &h);
      const EditorLayout layout = MakeEditorLayout(w, h, photos.front.width, photos.front.height,
                                                   side_w, side_h, zoom[0], zoom[1]);
      const Eigen::Vector2d mouse(io.MousePos.x, io.MousePos.y);
      auto panel_at = [&](const Eigen::Vector2d& p) {
        if (layout.front.Contains(p)) return 0;
        if (photos.has_side && layout.side.Contains(p)) return 1;
        if (layout.head.Contains(p)) return 2;
        return -1;
      };
      auto view_of = [](int panel) { return panel == 1 ? View::kSide : View::kFront; };
      auto save = [&]() {
        if (!options.save) return;
        if (saving.valid()) {
          say("still saving");
          return;
        }
        say("saving ...");
        DetectedFeatures f = session->features();
        saving = std::async(std::launch::async, [session, f = std::move(f), &options]() {
          std::pair<Status, std::string> r;
          PhotoHead full;
          r.first = session->Finalize(f, &full);
          if (r.first.ok()) r.first = options.save(full, &r.second);
          return r;
        });
      };
      auto toggle_pin = [&](PointRef p) {
        if (!p.valid()) return;
        const bool pin = !session->Pinned(p);
        const Status s = session->SetAnchored(p, pin);
        say(s.ok() ? (session->generic().points[p.point].name + (pin ? " pinned" : " unpinned"))
                   : s.message());
      };
      auto rerun = [&]() {
        const PointRef p = session->selected();
        const Contour* c = session->ContourOf(p);
        if (!c) {
          say("select a point of a contour first");
          return;
        }
        int moved = 0;
        const Status s = session->RerunSnakes(p.view, c->name, &moved);
        say(s.ok() ? "snakes on " + c->name + ": " + std::to_string(moved) + " points moved"
                   : s.message());
      };

      // Pointer.
      if (!io.WantCaptureMouse) {
        const int panel = panel_at(mouse);
        // Pick and snap distances keep their on-screen size as a photo is zoomed.
        if (panel >= 0 && panel < 2 && view_in_drag < 0)
          session->SetToleranceScale(1 / zoom[panel].zoom);
        if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && panel >= 0) {
          view_in_drag = panel;
          if (panel < 2)
            session->PointerDown(view_of(panel), layout.ToPhoto(view_of(panel), mouse),
                                 io.KeyShift);
        }
        if (ImGui::IsMouseDown(ImGuiMouseButton_Left) && view_in_drag >= 0) {
          if (view_in_drag < 2) {
            session->PointerMove(layout.ToPhoto(view_of(view_in_drag), mouse));
          } else {
            yaw -= io.MouseDelta.x * 0.01;
            pitch = std::clamp(pitch + io.MouseDelta.y * 0.01, -1.4, 1.4);
          }
        }
        if (panel >= 0 && panel < 2 && ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
          const PointRef p = session->Pick(view_of(panel), layout.ToPhoto(view_of(panel), mouse));
          session->Select(p);
          toggle_pin(p);
        }
        if (panel >= 0 && panel < 2 && ImGui::IsMouseDown(ImGuiMouseButton_Middle)) {
          PhotoZoom& z = zoom[panel];
          const double scale = panel == 1 ? layout.side_scale : layout.front_scale;
          const Image& img = panel == 1 ? photos.side : photos.front;
          if (z.center.x() < 0) z.center = Eigen::Vector2d(img.width / 2.0, img.height / 2.0);
          z.center -= Eigen::Vector2d(io.MouseDelta.x, io.MouseDelta.y) / scale;
        }
        if (io.MouseWheel != 0 && panel >= 0) {
          const double f = std::pow(1.15, io.MouseWheel);
          if (panel == 2) {
            head_zoom = std::clamp(head_zoom * f, 0.2, 8.0);
          } else {
            // Zoom about the pointer: the photo pixel under it stays there.
            PhotoZoom& z = zoom[panel];
            const View v = view_of(panel);
            const Image& img = panel == 1 ? photos.side : photos.front;
            if (z.center.x() < 0) z.center = Eigen::Vector2d(img.width / 2.0, img.height / 2.0);
            const Eigen::Vector2d under = layout.ToPhoto(v, mouse);
            const double nz = std::clamp(z.zoom * f, 1.0, 12.0);
            z.center = under + (z.center - under) * z.zoom / nz;
            z.zoom = nz;
          }
        }
      }
      if (ImGui::IsMouseReleased(ImGuiMouseButton_Left) && view_in_drag >= 0) {
        if (view_in_drag < 2) {
          const Status s = session->PointerUp(layout.ToPhoto(view_of(view_in_drag), mouse));
          if (!s.ok()) say(s.message());
        }
        view_in_drag = -1;
      }
      // Keys.
      if (!io.WantCaptureKeyboard) {
        const bool ctrl = io.KeyCtrl;
        if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Z)) {
          if (io.KeyShift ? session->Redo() : session->Undo())
            say(io.KeyShift ? "redone" : "undone");
        } else if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Y)) {
          if (session->Redo()) say("redone");
        } else if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_S)) {
          save();
        } else if (!ctrl && ImGui::IsKeyPressed(GLFW_KEY_A)) {
          toggle_pin(session->selected());
        } else if (!ctrl && ImGui::IsKeyPressed(GLFW_KEY_R)) {
          rerun();
        } else if (!ctrl && ImGui::IsKeyPressed(GLFW_KEY_F)) {
          zoom[0] = zoom[1] = PhotoZoom();
          yaw = kYaw, pitch = 0, head_zoom = kZoom;
        } else if (!ctrl && ImGui::IsKeyPressed(GLFW_KEY_H)) {
          help = !help;
        } else if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) {
          session->Select(PointRef());
        }
      }

      // Photos, contours and points.
      ImDrawList* dl = ImGui::GetBackgroundDrawList();
      DrawPhotoPanel(dl, layout, *session, View::kFront, front_tex, photos.front);
      if (photos.has_side) DrawPhotoPanel(dl, layout, *session, View::kSide, side_tex, photos.side);

      // Toolbar, selection and help over the head's panel; the status line.
      ImGui::SetNextWindowPos(ImVec2(layout.head.x + 8, 8), ImGuiCond_Always);
      ImGui::SetNextWindowSizeConstraints(
          ImVec2(0, 0), ImVec2(static_cast<float>(layout.head.w) - 16, layout.head.h - 16));
      ImGui::SetNextWindowBgAlpha(0.8f);
      ImGui::Begin("edit", nullptr,
                   ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove |
                       ImGuiWindowFlags_NoTitleBar);
      ImGui::BeginDisabled(!session->can_undo());
      if (ImGui::Button("Undo")) session->Undo();
      ImGui::EndDisabled();
      ImGui::SameLine();
      ImGui::BeginDisabled(!session->can_redo());
      if (ImGui::Button("Redo")) session->Redo();
      ImGui::EndDisabled();
      ImGui::SameLine();
      ImGui::BeginDisabled(!session->selected().valid());
      if (ImGui::Button(session->Pinned(session->selected()) ? "Unpin" : "Pin"))
        toggle_pin(session->selected());
      ImGui::SameLine();
      if (ImGui::Button("Snakes")) rerun();
      ImGui::EndDisabled();
      ImGui::SameLine();
      ImGui::BeginDisabled(!options.save || saving.valid());
      if (ImGui::Button("Save")) save();
      ImGui::EndDisabled();
      ImGui::SameLine();
      if (ImGui::Button("Help")) help = !help;
      const PointRef sel = session->selected();
      if (sel.valid()) {
        const DetectedPoint& d = session->features().points[sel.point];
        const bool sv = sel.view == View::kSide;
        const Contour* c = session->ContourOf(sel);
        ImGui::PushTextWrapPos(static_cast<float>(layout.head.w) - 40);
        ImGui::TextWrapped("%s (%s view%s%s): %s, confidence %.2f%s",
                           session->generic().points[sel.point].name.c_str(), sv ? "side" : "front",
                           c ? ", " : "", c ? c->name.c_str() : "",
                           (sv ? d.side_source : d.front_source).c_str(),
                           sv ? d.side_confidence : d.front_confidence,
                           session->Pinned(sel)                        ? ", pinned"
                           : (sv ? d.side_anchored : d.front_anchored) ? ", anchored"
                                                                       : "");
        ImGui::PopTextWrapPos();
      } else {
        ImGui::TextUnformatted("no point selected");
      }
      if (session->head_revision() != session->revision())
        ImGui::TextUnformatted("head: updating ...");
      else if (!sum.update_seconds.empty())
        ImGui::Text("head: updated in %.0f ms", 1000 * sum.update_seconds.back());
      else
        ImGui::TextUnformatted("head: current");
      if (help) {
        ImGui::Separator();
        ImGui::TextUnformatted(kHelp);
      }
      ImGui::End();
      dl->AddRectFilled(ImVec2(0, h - kEditorStatusHeight), ImVec2(w, h),
                        IM_COL32(30, 30, 34, 255));
      dl->AddText(ImVec2(8, h - kEditorStatusHeight + 5), IM_COL32(230, 230, 230, 255),
                  message.c_str());
      ImGui::Render();

      glViewport(0, 0, w, h);
      glDisable(GL_SCISSOR_TEST);
      glClearColor(0.93f, 0.93f, 0.91f, 1.f);
      glClearDepth(1.0);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      if (drawer) {
        // GL's viewport counts rows from the bottom; the panel is at the top.
        const int hx = static_cast<int>(layout.head.x), hw = static_cast<int>(layout.head.w),
                  hh = static_cast<int>(layout.head.h);
        glViewport(hx, h - hh, hw, hh);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDisable(GL_CULL_FACE);
        const Mesh& m = session->head().mesh;
        double near_plane, far_plane;
        drawer->Draw(m, OrbitCamera(ComputeBoundingBox(m.V), hw, hh, yaw, pitch, head_zoom),
                     draw_options, &near_plane, &far_plane);
        glViewport(0, 0, w, h);
      }
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      ++frames;
      if (last_frame && !options.screenshot.empty()) {
        status = WriteImage(options.screenshot, ReadFramebufferColor(w, h));
        if (!status.ok()) status = Status::OutputError(status.message());
      }
      glfwSwapBuffers(window);
      if (last_frame) break;
    }
    if (building.valid()) building.wait();
    if (saving.valid()) {
      const auto [s, m] = saving.get();
      sum.last_save = s;
      if (s.ok()) ++sum.saves;
    }
    glDeleteTextures(1, &front_tex);
    if (side_tex) glDeleteTextures(1, &side_tex);
    sum.frames = frames;
    sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }  // the drawer's GL objects go while the context is current
  CloseImGuiWindow(window);
  *summary = std::move(sum);
  return status;
}

}  // namespace headclone
