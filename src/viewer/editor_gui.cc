#include "viewer/editor_gui.h"

#include <GLFW/glfw3.h>  // key codes
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>

#include "render/offscreen_renderer.h"
#include "viewer/editor_help.h"
#include "viewer/editor_photo_panel.h"
#include "viewer/imgui_window.h"

namespace headclone {

namespace {

// A script's key (ScriptEvent::key) as the GLFW key code the keyboard gives ImGui.
int GlfwKey(int key) {
  if (key == ScriptEvent::kEscape) return GLFW_KEY_ESCAPE;
  if (key == ' ') return GLFW_KEY_SPACE;
  return GLFW_KEY_A + (key - 'A');
}

// Plays recorded events: the pointer's position and buttons hold until changed; a key is pressed
// for one frame.
class ScriptPlayer {
 public:
  explicit ScriptPlayer(const std::vector<ScriptEvent>& events) : events_(events) {}
  // The input on `frame`: the events of the frames up to it applied.
  InjectedInput Frame(int frame) {
    InjectedInput in;
    for (; next_ < events_.size() && events_[next_].frame <= frame; ++next_) {
      const ScriptEvent& e = events_[next_];
      switch (e.kind) {
        case ScriptEvent::Kind::kMouse:
          mouse_ = e.position;
          break;
        case ScriptEvent::Kind::kPress:
          buttons_[e.button] = true;
          break;
        case ScriptEvent::Kind::kRelease:
          buttons_[e.button] = false;
          break;
        case ScriptEvent::Kind::kKey:
          in.keys.push_back(GlfwKey(e.key));
          in.ctrl = e.ctrl;
          in.shift = e.shift;
          break;
        case ScriptEvent::Kind::kWheel:
          in.wheel += static_cast<float>(e.wheel);
          break;
      }
    }
    in.mouse = mouse_;
    for (int b = 0; b < 3; ++b) in.buttons[b] = buttons_[b];
    return in;
  }

 private:
  const std::vector<ScriptEvent>& events_;
  size_t next_ = 0;
  Eigen::Vector2d mouse_{-1, -1};
  bool buttons_[3] = {false, false, false};
};

// The editor from frame to frame around its session: the views (the photos' zoom, the head's
// orbit), the status line, and the head's rebuild and the save on second threads.
class EditorWindow {
 public:
  EditorWindow(EditSession* session, const EditorWindowOptions& options, ImGuiWindow* window)
      : session_(session),
        options_(options),
        window_(window),
        photos_(session->photos()),
        script_(options.script) {
    front_tex_ = window->UploadTexture(photos_.front);
    if (photos_.has_side) side_tex_ = window->UploadTexture(photos_.side);
    draw_options_.max_anisotropy = 1;
    last_revision_ = session->revision();
  }
  // Runs until the window closes (or max_frames); the summary of the run.
  Status Run(EditorSummary* summary);

 private:
  using Built = std::pair<Status, PhotoHead>;
  static constexpr double kYaw = 0.5, kZoom = 0.8;  // the head seen from three quarters, whole

  void Say(const std::string& m) {
    message_ = m;
    sum_.messages.push_back(m);
  }
  // Background work.
  void TakeBuild(bool wait);
  void UpdateHead(bool last_frame);
  void TakeSave(bool say);
  void Save();
  // The operator's actions.
  void TogglePin(PointRef p);
  void Rerun();
  void ReliefKey(int key);
  void InflationKey(int key);
  void CrossKey(int key);
  void SayReleased(EditorTool tool, bool had_region, InflationStroke drew);
  std::string BrushName() const {
    char s[48];
    const double mm = session_->relief_mm();
    std::snprintf(s, sizeof s, "%s %.1f mm", mm < 0 ? "push in" : "pull out", std::abs(mm));
    return s;
  }
  // Input.
  EditorLayout Layout() const;
  int PanelAt(const EditorLayout& layout, const Eigen::Vector2d& p) const;
  void HandlePointer(const EditorLayout& layout);
  void HandleZoom(const EditorLayout& layout, int panel);
  void HandleKeys();
  // Drawing.
  void DrawToolbar(const EditorLayout& layout);
  void DrawSelection(const EditorLayout& layout);
  void DrawFrame(const EditorLayout& layout);

  EditSession* session_;
  const EditorWindowOptions& options_;
  ImGuiWindow* window_;
  const NormalizedPhotos& photos_;
  ScriptPlayer script_;
  void* front_tex_ = nullptr;
  void* side_tex_ = nullptr;
  RenderOptions draw_options_;
  PhotoZoom zoom_[2];
  double yaw_ = kYaw, pitch_ = 0, head_zoom_ = kZoom;
  bool help_ = false;
  std::string message_ =
      "Drag a point, or draw over a contour; E: relief, G: inflation, C: cross sketch. H: help.";
  int view_in_drag_ = -1;  // the panel a left drag started in: 0 front, 1 side, 2 head
  // The head's rebuild and the save run on second threads.
  std::future<Built> building_;
  int building_revision_ = -1;
  std::future<std::pair<Status, std::string>> saving_;
  std::chrono::steady_clock::time_point edit_seen_ = std::chrono::steady_clock::now();
  bool stale_ = false;
  int last_revision_ = 0;
  EditorSummary sum_;
};

View ViewOf(int panel) { return panel == 1 ? View::kSide : View::kFront; }

// The head: take a finished rebuild (waiting for it with `wait`).
void EditorWindow::TakeBuild(bool wait) {
  if (!building_.valid()) return;
  if (!wait && building_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  Built b = building_.get();
  if (!b.first.ok()) {
    Say("the head could not be rebuilt: " + b.first.message());
    return;
  }
  session_->SetHead(std::move(b.second), building_revision_);
  if (building_revision_ == session_->revision() && stale_) {
    sum_.update_seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - edit_seen_).count());
    stale_ = false;
  }
}

// Takes a finished rebuild, starts one when the features moved on, takes a finished save; a
// scripted run's last frame shows the head of the last edit.
void EditorWindow::UpdateHead(bool last_frame) {
  TakeBuild(false);
  if (session_->revision() != last_revision_) {
    if (!stale_) edit_seen_ = std::chrono::steady_clock::now();
    stale_ = true;
    ++sum_.edits;
    last_revision_ = session_->revision();
  }
  if (!building_.valid() && session_->head_revision() != session_->revision()) {
    building_revision_ = session_->revision();
    EditState f = session_->state();
    building_ = std::async(std::launch::async, [session = session_, f = std::move(f)]() {
      Built b;
      b.first = session->BuildHead(f, &b.second);
      return b;
    });
  }
  if (saving_.valid() &&
      (last_frame || saving_.wait_for(std::chrono::seconds(0)) == std::future_status::ready))
    TakeSave(true);
  if (last_frame) {
    TakeBuild(true);
    if (session_->head_revision() != session_->revision()) {
      const Status s = session_->Rebuild();
      if (!s.ok()) Say("the head could not be rebuilt: " + s.message());
      stale_ = false;
    }
  }
}

// Waits for the save; `say`: puts its outcome on the status line.
void EditorWindow::TakeSave(bool say) {
  const auto [s, m] = saving_.get();
  sum_.last_save = s;
  if (s.ok()) ++sum_.saves;
  if (say) Say(s.ok() ? m : "save failed: " + s.message());
}

void EditorWindow::Save() {
  if (!options_.save) return;
  if (saving_.valid()) {
    Say("still saving");
    return;
  }
  Say("saving ...");
  EditState f = session_->state();
  saving_ =
      std::async(std::launch::async, [session = session_, f = std::move(f), &options = options_]() {
        std::pair<Status, std::string> r;
        PhotoHead full;
        r.first = session->Finalize(f, &full);
        if (r.first.ok()) r.first = options.save(full, f, &r.second);
        return r;
      });
}

void EditorWindow::TogglePin(PointRef p) {
  if (!p.valid()) return;
  const bool pin = !session_->Pinned(p);
  const Status s = session_->SetAnchored(p, pin);
  Say(s.ok() ? (session_->generic().points[p.point].name + (pin ? " pinned" : " unpinned"))
             : s.message());
}

void EditorWindow::Rerun() {
  const PointRef p = session_->selected();
  const Contour* c = session_->ContourOf(p);
  if (!c) {
    Say("select a point of a contour first");
    return;
  }
  int moved = 0;
  const Status s = session_->RerunSnakes(p.view, c->name, &moved);
  Say(s.ok() ? "snakes on " + c->name + ": " + std::to_string(moved) + " points moved"
             : s.message());
}

// The relief tool's keys: E toggles it, I and O push in and pull out, J and K change the height
// by 0.5 mm, Space ends the region.
void EditorWindow::ReliefKey(int key) {
  const bool on = session_->tool() == EditorTool::kRelief;
  const double mm = session_->relief_mm();
  if (key == GLFW_KEY_E) {
    session_->SetTool(on ? EditorTool::kPoints : EditorTool::kRelief);
    Say(on ? "points and contours" : "relief: drag round an area, then push (I) or pull (O) in it");
    return;
  }
  if (!on) return;
  if (key == GLFW_KEY_I || key == GLFW_KEY_O)
    session_->SetReliefMm(key == GLFW_KEY_I ? -std::abs(mm) : std::abs(mm));
  else if (key == GLFW_KEY_J || key == GLFW_KEY_K)
    session_->SetReliefMm(
        std::copysign(std::max(0.5, std::abs(mm) + (key == GLFW_KEY_K ? 0.5 : -0.5)), mm));
  else if (key == GLFW_KEY_SPACE)
    session_->EndReliefRegion();
  Say(key == GLFW_KEY_SPACE ? "relief: draw the next region" : "relief: " + BrushName());
}

// The inflation tool's keys: G toggles it, P makes the next stroke a profile curve, L a local
// profile's region (then its curve).
void EditorWindow::InflationKey(int key) {
  const bool on = session_->tool() == EditorTool::kInflation;
  if (key == GLFW_KEY_G) {
    session_->SetTool(on ? EditorTool::kPoints : EditorTool::kInflation);
    Say(on ? "points and contours"
           : "inflation: drag round the hair (a closed silhouette); P: its profile, L: a local "
             "one");
    return;
  }
  if (!on) return;
  session_->SetInflationNext(key == GLFW_KEY_P ? InflationStroke::kProfile
                                               : InflationStroke::kLocalRegion);
  Say(key == GLFW_KEY_P
          ? "inflation: draw the profile curve from the border sideways to the middle"
          : "inflation: drag round the part of the silhouette the next profile curve shapes");
}

// The cross sketch tool's keys: C toggles it, Space closes the sketch (the next stroke starts a
// new one).
void EditorWindow::CrossKey(int key) {
  const bool on = session_->tool() == EditorTool::kCrossSketch;
  if (key == GLFW_KEY_C) {
    session_->SetTool(on ? EditorTool::kPoints : EditorTool::kCrossSketch);
    Say(on ? "points and contours"
           : "cross sketch: draw two crossing strokes along the surface (hatching lines)");
    return;
  }
  session_->EndCrossSketch();
  Say("cross sketch: the next stroke starts a new sketch");
}

// The status line after a stroke of the relief, the inflation or the cross sketch tool was taken.
void EditorWindow::SayReleased(EditorTool tool, bool had_region, InflationStroke drew) {
  if (tool == EditorTool::kCrossSketch) {
    const int open = session_->open_cross_sketch();
    const size_t n = open < 0 ? 0 : session_->cross_sketches()[open].strokes.size();
    Say(n < 2 ? "cross sketch: now a stroke across it"
              : "cross sketch: the patch follows " + std::to_string(n) +
                    " strokes; Space: a new sketch");
    return;
  }
  if (tool == EditorTool::kRelief) {
    Say(had_region && session_->relief_view() == ViewOf(view_in_drag_)
            ? "relief: " + BrushName()
            : "relief: region drawn; draw in it to push in (I) or pull out (O)");
  } else if (tool == EditorTool::kInflation) {
    Say(drew == InflationStroke::kLocalRegion ? "inflation: local region drawn; draw its profile"
        : drew == InflationStroke::kProfile   ? "inflation: profile curve applied"
                                              : "inflation: the head follows the silhouette; P: "
                                                "its profile, L: a local one");
  }
}

EditorLayout EditorWindow::Layout() const {
  return MakeEditorLayout(window_->width(), window_->height(), photos_.front.width,
                          photos_.front.height, photos_.has_side ? photos_.side.width : 0,
                          photos_.has_side ? photos_.side.height : 0, zoom_[0], zoom_[1]);
}

// The panel at window pixel `p`: 0 front, 1 side, 2 head, -1 none.
int EditorWindow::PanelAt(const EditorLayout& layout, const Eigen::Vector2d& p) const {
  if (layout.front.Contains(p)) return 0;
  if (photos_.has_side && layout.side.Contains(p)) return 1;
  if (layout.head.Contains(p)) return 2;
  return -1;
}

// The left button drags points and strokes on the photos and orbits the head; the right one
// pins; the middle one and the wheel pan and zoom.
void EditorWindow::HandlePointer(const EditorLayout& layout) {
  const ImGuiIO& io = ImGui::GetIO();
  const Eigen::Vector2d mouse(io.MousePos.x, io.MousePos.y);
  if (!io.WantCaptureMouse) {
    const int panel = PanelAt(layout, mouse);
    // Pick and snap distances keep their on-screen size as a photo is zoomed.
    if (panel >= 0 && panel < 2 && view_in_drag_ < 0)
      session_->SetToleranceScale(1 / zoom_[panel].zoom);
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && panel >= 0) {
      view_in_drag_ = panel;
      if (panel < 2)
        session_->PointerDown(ViewOf(panel), layout.ToPhoto(ViewOf(panel), mouse), io.KeyShift);
    }
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left) && view_in_drag_ >= 0) {
      if (view_in_drag_ < 2) {
        session_->PointerMove(layout.ToPhoto(ViewOf(view_in_drag_), mouse));
      } else {
        yaw_ -= io.MouseDelta.x * 0.01;
        pitch_ = std::clamp(pitch_ + io.MouseDelta.y * 0.01, -1.4, 1.4);
      }
    }
    if (panel >= 0 && panel < 2 && ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
      const PointRef p = session_->Pick(ViewOf(panel), layout.ToPhoto(ViewOf(panel), mouse));
      session_->Select(p);
      TogglePin(p);
    }
    HandleZoom(layout, panel);
  }
  if (ImGui::IsMouseReleased(ImGuiMouseButton_Left) && view_in_drag_ >= 0) {
    if (view_in_drag_ < 2) {
      const bool had_region = !session_->relief_region().empty();
      const InflationStroke drew =
          session_->pointer_stroke() ? InflationStroke::kProfile : session_->inflation_next();
      const Status s = session_->PointerUp(layout.ToPhoto(ViewOf(view_in_drag_), mouse));
      if (!s.ok())
        Say(s.message());
      else
        SayReleased(session_->tool(), had_region, drew);
    }
    view_in_drag_ = -1;
  }
}

// The middle button pans a photo; the wheel zooms a photo about the pointer, or the head.
void EditorWindow::HandleZoom(const EditorLayout& layout, int panel) {
  const ImGuiIO& io = ImGui::GetIO();
  const Eigen::Vector2d mouse(io.MousePos.x, io.MousePos.y);
  if (panel >= 0 && panel < 2 && ImGui::IsMouseDown(ImGuiMouseButton_Middle)) {
    PhotoZoom& z = zoom_[panel];
    const double scale = panel == 1 ? layout.side_scale : layout.front_scale;
    const Image& img = panel == 1 ? photos_.side : photos_.front;
    if (z.center.x() < 0) z.center = Eigen::Vector2d(img.width / 2.0, img.height / 2.0);
    z.center -= Eigen::Vector2d(io.MouseDelta.x, io.MouseDelta.y) / scale;
  }
  if (io.MouseWheel != 0 && panel >= 0) {
    const double f = std::pow(1.15, io.MouseWheel);
    if (panel == 2) {
      head_zoom_ = std::clamp(head_zoom_ * f, 0.2, 8.0);
    } else {
      // Zoom about the pointer: the photo pixel under it stays there.
      PhotoZoom& z = zoom_[panel];
      const View v = ViewOf(panel);
      const Image& img = panel == 1 ? photos_.side : photos_.front;
      if (z.center.x() < 0) z.center = Eigen::Vector2d(img.width / 2.0, img.height / 2.0);
      const Eigen::Vector2d under = layout.ToPhoto(v, mouse);
      const double nz = std::clamp(z.zoom * f, 1.0, 12.0);
      z.center = under + (z.center - under) * z.zoom / nz;
      z.zoom = nz;
    }
  }
}

void EditorWindow::HandleKeys() {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantCaptureKeyboard) return;
  const bool ctrl = io.KeyCtrl;
  if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Z)) {
    if (io.KeyShift ? session_->Redo() : session_->Undo()) Say(io.KeyShift ? "redone" : "undone");
  } else if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_Y)) {
    if (session_->Redo()) Say("redone");
  } else if (ctrl && ImGui::IsKeyPressed(GLFW_KEY_S)) {
    Save();
  } else if (!ctrl &&
             (ImGui::IsKeyPressed(GLFW_KEY_C) || (ImGui::IsKeyPressed(GLFW_KEY_SPACE) &&
                                                  session_->tool() == EditorTool::kCrossSketch))) {
    CrossKey(ImGui::IsKeyPressed(GLFW_KEY_C) ? GLFW_KEY_C : GLFW_KEY_SPACE);
  } else if (!ctrl && (ImGui::IsKeyPressed(GLFW_KEY_E) || ImGui::IsKeyPressed(GLFW_KEY_I) ||
                       ImGui::IsKeyPressed(GLFW_KEY_O) || ImGui::IsKeyPressed(GLFW_KEY_J) ||
                       ImGui::IsKeyPressed(GLFW_KEY_K) || ImGui::IsKeyPressed(GLFW_KEY_SPACE))) {
    for (int k : {GLFW_KEY_E, GLFW_KEY_I, GLFW_KEY_O, GLFW_KEY_J, GLFW_KEY_K, GLFW_KEY_SPACE})
      if (ImGui::IsKeyPressed(k)) ReliefKey(k);
  } else if (!ctrl && (ImGui::IsKeyPressed(GLFW_KEY_G) || ImGui::IsKeyPressed(GLFW_KEY_P) ||
                       ImGui::IsKeyPressed(GLFW_KEY_L))) {
    for (int k : {GLFW_KEY_G, GLFW_KEY_P, GLFW_KEY_L})
      if (ImGui::IsKeyPressed(k)) InflationKey(k);
  } else if (!ctrl && ImGui::IsKeyPressed(GLFW_KEY_A)) {
    TogglePin(session_->selected());
  } else if (!ctrl && ImGui::IsKeyPressed(GLFW_KEY_R)) {
    Rerun();
  } else if (!ctrl && ImGui::IsKeyPressed(GLFW_KEY_F)) {
    zoom_[0] = zoom_[1] = PhotoZoom();
    yaw_ = kYaw, pitch_ = 0, head_zoom_ = kZoom;
  } else if (!ctrl && ImGui::IsKeyPressed(GLFW_KEY_H)) {
    help_ = !help_;
  } else if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) {
    session_->Select(PointRef());
    session_->EndReliefRegion();
    session_->EndCrossSketch();
    session_->SetInflationNext(InflationStroke::kSilhouette);
  }
}

// The toolbar, the selection and the help over the head's panel.
void EditorWindow::DrawToolbar(const EditorLayout& layout) {
  ImGui::SetNextWindowPos(ImVec2(layout.head.x + 8, 8), ImGuiCond_Always);
  ImGui::SetNextWindowSizeConstraints(
      ImVec2(0, 0), ImVec2(static_cast<float>(layout.head.w) - 16, layout.head.h - 16));
  ImGui::SetNextWindowBgAlpha(0.8f);
  ImGui::Begin(
      "edit", nullptr,
      ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoTitleBar);
  ImGui::BeginDisabled(!session_->can_undo());
  if (ImGui::Button("Undo")) session_->Undo();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!session_->can_redo());
  if (ImGui::Button("Redo")) session_->Redo();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!session_->selected().valid());
  if (ImGui::Button(session_->Pinned(session_->selected()) ? "Unpin" : "Pin"))
    TogglePin(session_->selected());
  ImGui::SameLine();
  if (ImGui::Button("Snakes")) Rerun();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!options_.save || saving_.valid());
  if (ImGui::Button("Save")) Save();
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Help")) help_ = !help_;
  DrawSelection(layout);
  if (session_->head_revision() != session_->revision())
    ImGui::TextUnformatted("head: updating ...");
  else if (!sum_.update_seconds.empty())
    ImGui::Text("head: updated in %.0f ms", 1000 * sum_.update_seconds.back());
  else
    ImGui::TextUnformatted("head: current");
  if (help_) {
    ImGui::Separator();
    ImGui::TextUnformatted(kEditorHelp);
  }
  ImGui::End();
}

// The selected point: its name, view, contour, source, confidence and whether it is fixed.
void EditorWindow::DrawSelection(const EditorLayout& layout) {
  const PointRef sel = session_->selected();
  if (!sel.valid()) {
    ImGui::TextUnformatted("no point selected");
    return;
  }
  const ViewPoint& d = session_->features().points[sel.point].view(sel.view);
  const Contour* c = session_->ContourOf(sel);
  ImGui::PushTextWrapPos(static_cast<float>(layout.head.w) - 40);
  ImGui::TextWrapped("%s (%s view%s%s): %s, confidence %.2f%s",
                     session_->generic().points[sel.point].name.c_str(),
                     sel.view == View::kSide ? "side" : "front", c ? ", " : "",
                     c ? c->name.c_str() : "", PointSourceName(d.source), d.confidence,
                     session_->Pinned(sel) ? ", pinned"
                     : d.anchored          ? ", anchored"
                                           : "");
  ImGui::PopTextWrapPos();
}

// The photos with their contours and points, the panels over the head, the status line; the
// head.
void EditorWindow::DrawFrame(const EditorLayout& layout) {
  const int w = window_->width(), h = window_->height();
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  DrawEditorPhotoPanel(dl, layout, *session_, View::kFront, front_tex_, photos_.front);
  if (photos_.has_side)
    DrawEditorPhotoPanel(dl, layout, *session_, View::kSide, side_tex_, photos_.side);
  DrawToolbar(layout);
  dl->AddRectFilled(ImVec2(0, h - kEditorStatusHeight), ImVec2(w, h), IM_COL32(30, 30, 34, 255));
  dl->AddText(ImVec2(8, h - kEditorStatusHeight + 5), IM_COL32(230, 230, 230, 255),
              message_.c_str());
  window_->Clear();
  const int hx = static_cast<int>(layout.head.x), hw = static_cast<int>(layout.head.w),
            hh = static_cast<int>(layout.head.h);
  const Mesh& m = session_->head().mesh;
  window_->DrawMesh(m, OrbitCamera(ComputeBoundingBox(m.V), hw, hh, yaw_, pitch_, head_zoom_),
                    draw_options_, hx, 0, hw, hh);
}

Status EditorWindow::Run(EditorSummary* summary) {
  const bool scripted = !options_.script.empty();
  const auto start = std::chrono::steady_clock::now();
  int frames = 0;
  Status status;
  while (status.ok() && !window_->ShouldClose()) {
    const bool last_frame = options_.max_frames > 0 && frames + 1 >= options_.max_frames;
    UpdateHead(last_frame);
    if (scripted) {
      const InjectedInput input = script_.Frame(frames);
      window_->BeginFrame(&input);
    } else {
      window_->BeginFrame();
    }
    const EditorLayout layout = Layout();
    HandlePointer(layout);
    HandleKeys();
    DrawFrame(layout);
    ++frames;
    status = window_->EndFrame(last_frame ? options_.screenshot : "");
    if (last_frame) break;
  }
  if (building_.valid()) building_.wait();
  if (saving_.valid()) TakeSave(false);
  sum_.frames = frames;
  sum_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  *summary = std::move(sum_);
  return status;
}

}  // namespace

bool EditorDisplayAvailable() { return ImGuiWindow::DisplayAvailable(); }

Status RunEditor(EditSession* session, const EditorWindowOptions& options, EditorSummary* summary) {
  ReleaseOffscreenContext();  // the pipeline's calibration renderer left its context current
  std::unique_ptr<ImGuiWindow> window;
  const Status opened =
      ImGuiWindow::Open("headclone edit", options.width, options.height, options.vsync, &window);
  if (!opened.ok()) return opened;
  EditorWindow editor(session, options, window.get());
  return editor.Run(summary);
}

}  // namespace headclone
