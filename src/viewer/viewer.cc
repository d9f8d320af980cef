#include "viewer/viewer.h"

#include <GLFW/glfw3.h>  // key codes
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "viewer/imgui_window.h"

namespace headclone {

void Playback::Advance(double dt) {
  if (!playing || clip.rows() == 0) return;
  time += dt;
  if (time > length()) {
    if (loop && length() > 0) {
      time = std::fmod(time, length());
    } else {
      time = length();
      playing = false;
    }
  }
}

Eigen::VectorXd Playback::Current() const {
  if (clip.rows() == 0) return manual;
  const double f = std::clamp(time * fps, 0.0, static_cast<double>(clip.rows() - 1));
  const int a = static_cast<int>(f), b = std::min<int>(a + 1, clip.rows() - 1);
  const double t = f - a;
  return ((1 - t) * clip.row(a) + t * clip.row(b)).transpose();
}

namespace {

struct Orbit {
  double yaw = 0, pitch = 0, zoom = 1;
  Camera CameraFor(const BoundingBox& box, int w, int h) const {
    return OrbitCamera(box, w, h, yaw, pitch, zoom);
  }
};

// Orbit with the left mouse button outside the panel; keys when the panel has no focus.
void HandleInput(Orbit* orbit, Playback* playback) {
  const ImGuiIO& io = ImGui::GetIO();
  if (!io.WantCaptureMouse) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      orbit->yaw -= io.MouseDelta.x * 0.01;
      orbit->pitch = std::clamp(orbit->pitch + io.MouseDelta.y * 0.01, -1.4, 1.4);
    }
    if (io.MouseWheel != 0)
      orbit->zoom = std::clamp(orbit->zoom * std::pow(1.1, io.MouseWheel), 0.2, 8.0);
  }
  if (!io.WantCaptureKeyboard) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space)))
      playback->playing = !playback->playing;
    if (ImGui::IsKeyPressed(GLFW_KEY_R)) *orbit = Orbit();
    if (ImGui::IsKeyPressed(GLFW_KEY_Z)) playback->manual.setZero();
  }
}

// The panel: the frame rate, the clip's controls and a slider per MPA.
void DrawPanel(const MpaRig& rig, int height, Playback* playback) {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(330, height - 20.f), ImGuiCond_FirstUseEver);
  ImGui::Begin("headclone");
  ImGui::Text("%.0f fps", ImGui::GetIO().Framerate);
  if (playback->clip.rows() > 0) {
    if (ImGui::Button(playback->playing ? "Pause" : "Play")) playback->playing = !playback->playing;
    ImGui::SameLine();
    ImGui::Checkbox("loop", &playback->loop);
    float t = static_cast<float>(playback->time);
    if (ImGui::SliderFloat("time (s)", &t, 0.f, static_cast<float>(playback->length()))) {
      playback->time = t;
      playback->playing = false;
    }
  }
  const bool clip_drives = playback->clip.rows() > 0;
  const Eigen::VectorXd shown = playback->Current();
  ImGui::Separator();
  ImGui::TextUnformatted(clip_drives ? "MPAs (from the clip)" : "MPAs");
  for (int i = 0; i < rig.num_mpas(); ++i) {
    float v = static_cast<float>(clip_drives ? shown[i] : playback->manual[i]);
    if (ImGui::SliderFloat(rig.names()[i].c_str(), &v, static_cast<float>(rig.min(i)),
                           static_cast<float>(rig.max(i))) &&
        !clip_drives)
      playback->manual[i] = v;
  }
  ImGui::Separator();
  ImGui::TextWrapped(
      "Drag: orbit. Wheel: zoom. Space: play/pause. R: reset the view. Z: zero the "
      "sliders. Close the window to quit.");
  ImGui::End();
}

}  // namespace

Status RunViewer(const Mesh& head, const MpaRig& rig, Playback playback,
                 const ViewerOptions& options, ViewerSummary* summary) {
  std::unique_ptr<ImGuiWindow> window;
  const Status opened =
      ImGuiWindow::Open("headclone view", options.width, options.height, options.vsync, &window);
  if (!opened.ok()) return opened;
  Mesh frame = head;
  frame.morph_targets.clear();
  const BoundingBox box = ComputeBoundingBox(head.V);
  RenderOptions draw_options;
  draw_options.max_anisotropy = 1;  // 44 instead of 27 fps at 1280 x 800 on llvmpipe
  if (playback.manual.size() != rig.num_mpas())
    playback.manual = Eigen::VectorXd::Zero(rig.num_mpas());
  playback.playing = options.start_playing && playback.clip.rows() > 0;
  Orbit orbit;
  Status status;
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  int frames = 0;
  while (!window->ShouldClose()) {
    window->BeginFrame();
    const auto now = std::chrono::steady_clock::now();
    playback.Advance(std::chrono::duration<double>(now - last).count());
    last = now;
    HandleInput(&orbit, &playback);
    DrawPanel(rig, options.height, &playback);
    const int w = window->width(), h = window->height();
    rig.Evaluate(playback.Current(), &frame.V);
    frame.N.resize(0, 3);
    window->Clear();
    window->DrawMesh(frame, orbit.CameraFor(box, w, h), draw_options, 0, 0, w, h);
    ++frames;
    const bool last_frame = options.max_frames > 0 && frames >= options.max_frames;
    status = window->EndFrame(last_frame ? options.screenshot : "");
    if (last_frame) break;
  }
  summary->frames = frames;
  summary->seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return status;
}

}  // namespace headclone
