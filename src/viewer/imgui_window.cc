#include "viewer/imgui_window.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

namespace headclone {

bool ImGuiWindow::DisplayAvailable() {
  if (!glfwInit()) return false;
  glfwTerminate();
  return true;
}

Status ImGuiWindow::Open(const char* what, int width, int height, bool vsync,
                         std::unique_ptr<ImGuiWindow>* out) {
  if (!glfwInit())
    return Status::ProcessingError(std::string("no display for the ") + what +
                                   " window (run under X, or xvfb-run -a)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  GLFWwindow* glfw_window = glfwCreateWindow(width, height, what, nullptr, nullptr);
  if (!glfw_window) {
    glfwTerminate();
    return Status::ProcessingError("cannot open an OpenGL 3.3 window");
  }
  glfwMakeContextCurrent(glfw_window);
  glfwSwapInterval(vsync ? 1 : 0);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the user's files
  ImGui_ImplGlfw_InitForOpenGL(glfw_window, true);
  ImGui_ImplOpenGL3_Init("#version 330");
  std::unique_ptr<ImGuiWindow> window(new ImGuiWindow);
  window->window_ = glfw_window;
  const Status s = MeshDrawer::Create(&window->drawer_);
  if (!s.ok()) return s;  // the destructor closes the window
  *out = std::move(window);
  return Status::Ok();
}

ImGuiWindow::~ImGuiWindow() {
  // The GL objects go while the context is current.
  if (!textures_.empty())
    glDeleteTextures(static_cast<GLsizei>(textures_.size()), textures_.data());
  drawer_.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

bool ImGuiWindow::ShouldClose() const { return glfwWindowShouldClose(window_); }

void ImGuiWindow::BeginFrame(const InjectedInput* input) {
  glfwPollEvents();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  if (input) {
    ImGuiIO& io = ImGui::GetIO();
    for (int k = 0; k < 512; ++k) io.KeysDown[k] = false;
    for (int k : input->keys) io.KeysDown[k] = true;
    io.KeyCtrl = input->ctrl;
    io.KeyShift = input->shift;
    io.MouseWheel = input->wheel;
    io.MousePos =
        ImVec2(static_cast<float>(input->mouse.x()), static_cast<float>(input->mouse.y()));
    for (int b = 0; b < 3; ++b) io.MouseDown[b] = input->buttons[b];
  }
  ImGui::NewFrame();
  glfwGetFramebufferSize(window_, &width_, &height_);
}

void ImGuiWindow::Clear() {
  glViewport(0, 0, width_, height_);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0.93f, 0.93f, 0.91f, 1.f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void ImGuiWindow::DrawMesh(const Mesh& mesh, const Camera& camera, const RenderOptions& options,
                           int x, int y, int w, int h) {
  glViewport(x, height_ - y - h, w, h);  // GL counts rows from the bottom
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  double near_plane, far_plane;
  drawer_->Draw(mesh, camera, options, &near_plane, &far_plane);
  glViewport(0, 0, width_, height_);
}

void* ImGuiWindow::UploadTexture(const Image& img) {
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
  textures_.push_back(tex);
  return reinterpret_cast<void*>(static_cast<intptr_t>(tex));
}

Status ImGuiWindow::EndFrame(const std::string& screenshot) {
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  Status status;
  if (!screenshot.empty()) {
    status = WriteImage(screenshot, ReadFramebufferColor(width_, height_));
    if (!status.ok()) status = Status::OutputError(status.message());
  }
  glfwSwapBuffers(window_);
  return status;
}

}  // namespace headclone
