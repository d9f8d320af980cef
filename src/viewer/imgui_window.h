#pragma once
// The GLFW window with an OpenGL 3.3 core context and Dear ImGui on it, shared by the viewer and
// the editor: opened and closed in one place.

struct GLFWwindow;

#include "core/status.h"

namespace headclone {

/// Opens the window, makes its context current and sets up ImGui (no imgui.ini is written).
/// Errors say that there is no display (run under X, or xvfb-run -a) or no OpenGL 3.3. `what`
/// names the tool in the messages and the title ("headclone view").
Status OpenImGuiWindow(const char* what, int width, int height, bool vsync, GLFWwindow** window);
/// Shuts ImGui down and closes the window (GL objects must be gone before).
void CloseImGuiWindow(GLFWwindow* window);

}  // namespace headclone
