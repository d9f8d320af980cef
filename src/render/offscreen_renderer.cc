#include "render/offscreen_renderer.h"

#include "render/mesh_drawer.h"

#define EGL_EGLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace headclone {

namespace {

std::string EglError(const char* what) {
  char buf[64];
  snprintf(buf, sizeof(buf), " (EGL error 0x%x)", eglGetError());
  return std::string(what) + buf;
}

// The colour attachments: the lit colour and, when asked for, the albedo.
const GLenum kColorAttachments[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};

// A multisampled framebuffer to draw into and a single-sample one to read back (one single-sample
// framebuffer for both without anti-aliasing), kept for the next render of the same size
// (allocating and first touching tens of megabytes cost more than many renders do).
struct Framebuffers {
  int width = 0, height = 0, samples = 0, colors = 0;
  GLuint fbo[2] = {0, 0}, color_rb[4] = {0, 0, 0, 0}, depth_rb[2] = {0, 0};
  // Allocates the framebuffers of the width, height, samples and colors set. One sample is drawn
  // into the single-sample framebuffer itself: a multisampled renderbuffer asked for one sample
  // gets the driver's smallest count (4 on llvmpipe), which is not what "1" asks for. Released
  // again when they are incomplete.
  Status Allocate() {
    glGenFramebuffers(2, fbo);
    glGenRenderbuffers(4, color_rb);
    glGenRenderbuffers(2, depth_rb);
    for (int i = samples > 1 ? 0 : 1; i < 2; ++i) {
      const int n = i == 0 ? samples : 0;
      glBindFramebuffer(GL_FRAMEBUFFER, fbo[i]);
      for (int c = 0; c < colors; ++c) {
        glBindRenderbuffer(GL_RENDERBUFFER, color_rb[2 * i + c]);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, n, GL_RGBA8, width, height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, kColorAttachments[c], GL_RENDERBUFFER,
                                  color_rb[2 * i + c]);
      }
      glBindRenderbuffer(GL_RENDERBUFFER, depth_rb[i]);
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, n, GL_DEPTH_COMPONENT32F, width, height);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb[i]);
      glDrawBuffers(colors, kColorAttachments);
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        Release();
        return Status::ProcessingError("offscreen framebuffer is incomplete");
      }
    }
    return Status::Ok();
  }
  void Release() {
    glDeleteFramebuffers(2, fbo);
    glDeleteRenderbuffers(4, color_rb);
    glDeleteRenderbuffers(2, depth_rb);
  }
};
constexpr size_t kKeptFramebuffers = 4;  // a scan's probe, front and side views, previews

// The EGL displays renderers can be made on: the surfaceless platform's, and the display of
// Mesa's software device (EGL_EXT_platform_device) when there is one. Each display is a Mesa
// screen with its own rasterizer; llvmpipe rasterizes one scene at a time per screen, so the
// renders of contexts on one display queue behind each other and those on two do not.
const std::vector<EGLDisplay>& EglDisplays() {
  static const std::vector<EGLDisplay> displays = [] {
    std::vector<EGLDisplay> d;
    d.push_back(eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr));
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
        eglGetProcAddress("eglQueryDeviceStringEXT"));
    if (!client || !std::strstr(client, "EGL_EXT_platform_device") || !query_devices ||
        !device_string)
      return d;
    EGLDeviceEXT devices[16];
    EGLint n = 0;
    if (!query_devices(16, devices, &n)) return d;
    for (EGLint i = 0; i < n; ++i) {
      const char* ext = device_string(devices[i], EGL_EXTENSIONS);
      if (!ext || !std::strstr(ext, "EGL_MESA_device_software")) continue;
      const EGLDisplay display =
          eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      if (display != EGL_NO_DISPLAY && display != d[0]) d.push_back(display);
      break;
    }
    return d;
  }();
  return displays;
}

// Resolves the multisampled framebuffer into the single-sample one: each colour attachment on its
// own, then the depth.
void Resolve(const Framebuffers& fb) {
  const int W = fb.width, H = fb.height;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fb.fbo[0]);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fb.fbo[1]);
  for (int c = 0; c < fb.colors; ++c) {
    glReadBuffer(kColorAttachments[c]);
    glDrawBuffer(kColorAttachments[c]);
    glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
}

// Distances from the camera plane, top row first, from the depth buffer's window depths (W x H,
// bottom row first) of a projection with these planes; +inf where nothing was drawn.
std::vector<float> EyeDepths(const std::vector<float>& zbuf, int W, int H, bool orthographic,
                             double near_plane, double far_plane) {
  std::vector<float> depth(static_cast<size_t>(W) * H, std::numeric_limits<float>::infinity());
  for (int y = 0; y < H; ++y) {
    const int src_row = H - 1 - y;
    for (int x = 0; x < W; ++x) {
      const size_t si = static_cast<size_t>(src_row) * W + x;
      const float d = zbuf[si];
      if (d < 1.f) {
        const double ndc = 2.0 * d - 1.0;
        double eye_z;
        if (orthographic) {
          eye_z = 0.5 * (ndc * (far_plane - near_plane) + far_plane + near_plane);
        } else {
          eye_z = 2.0 * far_plane * near_plane /
                  (far_plane + near_plane - ndc * (far_plane - near_plane));
        }
        depth[static_cast<size_t>(y) * W + x] = static_cast<float>(eye_z);
      }
    }
  }
  return depth;
}

}  // namespace

Status RenderOptions::Check() const {
  if (samples < 1 || samples > 16)
    return Status::InvalidArgument("render samples must be in 1..16");
  if (max_anisotropy < 1 || max_anisotropy > 16)
    return Status::InvalidArgument("anisotropy must be in 1..16");
  if (ambient < 0 || diffuse < 0) return Status::InvalidArgument("light strengths must be >= 0");
  if (light_direction.norm() == 0)
    return Status::InvalidArgument("light direction must be non-zero");
  return Status::Ok();
}

bool RenderResult::Covered(int x, int y) const { return std::isfinite(DepthAt(x, y)); }

struct OffscreenRenderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::unique_ptr<MeshDrawer> drawer;
  std::string name;
  std::vector<Framebuffers> kept;  // most recently used last

  // The kept framebuffers of this size, sample count and colour attachments (made most recently
  // used), or new ones in place of the least recently used beyond kKeptFramebuffers.
  Status FramebuffersFor(int width, int height, int samples, int colors, const Framebuffers** fb) {
    auto found = std::find_if(kept.begin(), kept.end(), [&](const Framebuffers& f) {
      return f.width == width && f.height == height && f.samples == samples && f.colors == colors;
    });
    if (found != kept.end()) {
      std::rotate(found, found + 1, kept.end());  // most recently used last
    } else {
      if (kept.size() >= kKeptFramebuffers) {
        kept.front().Release();
        kept.erase(kept.begin());
      }
      Framebuffers made;
      made.width = width, made.height = height, made.samples = samples, made.colors = colors;
      const Status s = made.Allocate();
      if (!s.ok()) return s;
      kept.push_back(made);
    }
    *fb = &kept.back();
    return Status::Ok();
  }

  ~Impl() {
    if (display != EGL_NO_DISPLAY) {
      if (context != EGL_NO_CONTEXT) {
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
        drawer.reset();  // its GL objects belong to this context
        for (auto& f : kept) f.Release();
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(display, context);
      }
      // No eglTerminate: the display is shared by every renderer of the process.
    }
  }
};

OffscreenRenderer::OffscreenRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OffscreenRenderer::~OffscreenRenderer() = default;
std::string OffscreenRenderer::RendererName() const { return impl_->name; }

int OffscreenRenderer::Displays() { return static_cast<int>(EglDisplays().size()); }

Status OffscreenRenderer::Create(std::unique_ptr<OffscreenRenderer>* renderer, int display) {
  const std::vector<EGLDisplay>& displays = EglDisplays();
  if (display < 0 || display >= static_cast<int>(displays.size()))
    return Status::InvalidArgument("render display " + std::to_string(display) +
                                   " does not exist (this machine has " +
                                   std::to_string(displays.size()) + ")");
  auto impl = std::make_unique<Impl>();
  impl->display = displays[display];
  if (impl->display == EGL_NO_DISPLAY) {
    return Status::ProcessingError(EglError("no EGL surfaceless display (install libegl-mesa0)"));
  }
  EGLint major = 0, minor = 0;
  if (!eglInitialize(impl->display, &major, &minor)) {
    impl->display = EGL_NO_DISPLAY;
    return Status::ProcessingError(EglError("cannot initialize EGL"));
  }
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config;
  EGLint count = 0;
  if (!eglChooseConfig(impl->display, config_attribs, &config, 1, &count) || count == 0) {
    return Status::ProcessingError(EglError("no EGL config for desktop OpenGL"));
  }
  if (!eglBindAPI(EGL_OPENGL_API)) return Status::ProcessingError(EglError("cannot bind OpenGL"));
  const EGLint ctx_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                3,
                                EGL_CONTEXT_MINOR_VERSION,
                                3,
                                EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                EGL_NONE};
  impl->context = eglCreateContext(impl->display, config, EGL_NO_CONTEXT, ctx_attribs);
  if (impl->context == EGL_NO_CONTEXT) {
    return Status::ProcessingError(EglError("cannot create an OpenGL 3.3 core context"));
  }
  if (!eglMakeCurrent(impl->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl->context)) {
    return Status::ProcessingError(EglError("cannot make the OpenGL context current"));
  }
  impl->name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  Status s = MeshDrawer::Create(&impl->drawer);
  if (!s.ok()) return s;
  renderer->reset(new OffscreenRenderer(std::move(impl)));
  return Status::Ok();
}

void ReleaseOffscreenContext() {
  const EGLDisplay display = eglGetCurrentDisplay();
  if (display != EGL_NO_DISPLAY)
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

Status OffscreenRenderer::Render(const Mesh& mesh, const Camera& camera,
                                 const RenderOptions& options, RenderResult* result) {
  Status s = options.Check();
  if (!s.ok()) return s;
  const int W = camera.width, H = camera.height;
  if (W <= 0 || H <= 0 || W > 8192 || H > 8192) {
    return Status::InvalidArgument("render size must be in 1..8192 pixels");
  }
  if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context)) {
    return Status::ProcessingError(EglError("cannot make the OpenGL context current"));
  }
  const int samples = std::max(1, options.samples);
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (samples > std::max(1, max_samples)) {
    return Status::InvalidArgument("render samples: this OpenGL (" + impl_->name +
                                   ") draws at most " + std::to_string(max_samples) + ", not " +
                                   std::to_string(samples));
  }
  const bool resolve = samples > 1;
  const int colors = options.albedo ? 2 : 1;  // colour attachments: lit (and albedo)
  const Framebuffers* fb = nullptr;
  if (!(s = impl_->FramebuffersFor(W, H, samples, colors, &fb)).ok()) return s;
  glBindFramebuffer(GL_FRAMEBUFFER, resolve ? fb->fbo[0] : fb->fbo[1]);
  glDrawBuffers(colors, kColorAttachments);
  glViewport(0, 0, W, H);
  glClearColor(options.background.x(), options.background.y(), options.background.z(), 1.f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);

  double near_plane = 0, far_plane = 1;
  impl_->drawer->Draw(mesh, camera, options, &near_plane, &far_plane);

  // Resolve and read back.
  if (resolve) Resolve(*fb);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fb->fbo[1]);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  Image color = ReadFramebufferColor(W, H);
  Image albedo;
  if (options.albedo) {
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    albedo = ReadFramebufferColor(W, H);
  }
  std::vector<float> zbuf(static_cast<size_t>(W) * H);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, zbuf.data());
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) return Status::ProcessingError("OpenGL error " + std::to_string(err));

  result->width = W;
  result->height = H;
  result->color = std::move(color);
  result->albedo = std::move(albedo);
  result->depth = EyeDepths(zbuf, W, H, camera.orthographic, near_plane, far_plane);
  return Status::Ok();
}

void DrawDisc(Image* image, const Eigen::Vector2d& c, double r, const Eigen::Vector3f& color) {
  const int x0 = std::max(0, static_cast<int>(std::floor(c.x() - r - 1)));
  const int x1 = std::min(image->width - 1, static_cast<int>(std::ceil(c.x() + r + 1)));
  const int y0 = std::max(0, static_cast<int>(std::floor(c.y() - r - 1)));
  const int y1 = std::min(image->height - 1, static_cast<int>(std::ceil(c.y() + r + 1)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double d = std::hypot(x + 0.5 - c.x(), y + 0.5 - c.y());
      const float a = static_cast<float>(std::clamp(r + 0.5 - d, 0.0, 1.0));  // anti-aliased edge
      if (a <= 0) continue;
      for (int k = 0; k < std::min(3, image->channels); ++k)
        image->at(x, y, k) = (1 - a) * image->at(x, y, k) + a * color[k];
    }
  }
}

void DrawLine(Image* image, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width,
              const Eigen::Vector3f& color) {
  const double len = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / std::max(0.5, width * 0.5))));
  for (int i = 0; i <= steps; ++i)
    DrawDisc(image, a + (b - a) * (double(i) / steps), 0.5 * width, color);
}

namespace {
Image Concat(const std::vector<Image>& images, const Eigen::Vector3f& bg, bool horizontal) {
  int w = 0, h = 0;
  for (const auto& im : images) {
    (horizontal ? w : h) += horizontal ? im.width : im.height;
    int& other = horizontal ? h : w;
    other = std::max(other, horizontal ? im.height : im.width);
  }
  Image out(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = bg[c];
  int offset = 0;
  for (const auto& im : images) {
    const Image rgb = ToRgb(im);
    const int x0 = horizontal ? offset : 0, y0 = horizontal ? 0 : offset;
    for (int y = 0; y < rgb.height; ++y)
      for (int x = 0; x < rgb.width; ++x)
        for (int c = 0; c < 3; ++c) out.at(x0 + x, y0 + y, c) = rgb.at(x, y, c);
    offset += horizontal ? im.width : im.height;
  }
  return out;
}
}  // namespace

Image HorizontalConcat(const std::vector<Image>& images, const Eigen::Vector3f& bg) {
  return Concat(images, bg, true);
}

Image VerticalConcat(const std::vector<Image>& images, const Eigen::Vector3f& bg) {
  return Concat(images, bg, false);
}

}  // namespace headclone
