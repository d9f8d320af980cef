#pragma once
// The one window of the GUI module, shared by the viewer and the editor: GLFW with an OpenGL 3.3
// core context, Dear ImGui on it and a MeshDrawer for the head. Opened and closed in one place;
// a frame is BeginFrame, the caller's ImGui calls, Clear and DrawMesh, EndFrame. The GLFW, ImGui
// and OpenGL calls of the set-up and of the frame are here only; the viewer and the editor make
// their own ImGui widget calls between BeginFrame and EndFrame.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/status.h"
#include "render/mesh_drawer.h"

struct GLFWwindow;

namespace headclone {

/// Input that replaces the mouse's and keyboard's for one frame (scripted runs): recorded events
/// take the path the pointer and the keys take.
struct InjectedInput {
  Eigen::Vector2d mouse{-1, -1};            ///< window pixels
  bool buttons[3] = {false, false, false};  ///< left, right, middle held
  std::vector<int> keys;                    ///< GLFW key codes pressed on this frame
  bool ctrl = false, shift = false;
  float wheel = 0;  ///< notches (up positive)
};

class ImGuiWindow {
 public:
  /// Whether a window can be opened here (an X display GLFW can use).
  static bool DisplayAvailable();
  /// Opens the window, makes its context current, sets up ImGui (no imgui.ini is written) and the
  /// mesh drawer. Errors say that there is no display (run under X, or xvfb-run -a) or no
  /// OpenGL 3.3. `what` names the tool in the messages and the title ("headclone view").
  static Status Open(const char* what, int width, int height, bool vsync,
                     std::unique_ptr<ImGuiWindow>* window);
  /// Frees the textures and the drawer (with the context current), shuts ImGui down and closes
  /// the window.
  ~ImGuiWindow();
  ImGuiWindow(const ImGuiWindow&) = delete;
  ImGuiWindow& operator=(const ImGuiWindow&) = delete;

  bool ShouldClose() const;
  /// Polls the events and starts an ImGui frame; `input` (scripted runs) replaces the pointer,
  /// the buttons, the keys and the wheel the events gave.
  void BeginFrame(const InjectedInput* input = nullptr);
  /// The framebuffer's size on this frame (pixels).
  int width() const { return width_; }
  int height() const { return height_; }
  /// Clears the framebuffer to the background colour.
  void Clear();
  /// Draws `mesh` seen by `camera` into the rectangle (x, y from the top left; w by h pixels),
  /// depth-tested.
  void DrawMesh(const Mesh& mesh, const Camera& camera, const RenderOptions& options, int x, int y,
                int w, int h);
  /// Uploads an image (RGB, linear filtering) for ImGui to draw; freed with the window.
  void* UploadTexture(const Image& image);
  /// Draws ImGui's frame over the scene, writes the frame to `screenshot` (PNG) if set, and
  /// shows it. Errors: the screenshot could not be written (the frame is shown anyway).
  Status EndFrame(const std::string& screenshot = "");

 private:
  ImGuiWindow() = default;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<MeshDrawer> drawer_;
  std::vector<unsigned> textures_;
  int width_ = 0, height_ = 0;
};

}  // namespace headclone
