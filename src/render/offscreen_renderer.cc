#include "render/offscreen_renderer.h"

#define EGL_EGLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace headclone {

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
layout(location = 3) in vec3 color;
uniform mat4 view;
uniform mat4 projection;
out vec3 v_normal;
out vec2 v_uv;
out vec3 v_color;
void main() {
  v_normal = mat3(view) * normal;
  v_uv = uv;
  v_color = color;
  gl_Position = projection * view * vec4(position, 1.0);
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 v_normal;
in vec2 v_uv;
in vec3 v_color;
uniform sampler2D albedo_map;
uniform int use_map;
uniform vec3 base_color;
uniform vec3 light_dir;
uniform float ambient;
uniform float diffuse;
out vec4 frag;
void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;  // lit from both sides: open scans and eye openings
  vec3 albedo = base_color * v_color;
  if (use_map == 1) albedo *= texture(albedo_map, v_uv).rgb;
  float lambert = max(dot(n, normalize(light_dir)), 0.0);
  frag = vec4(clamp(albedo * (ambient + diffuse * lambert), 0.0, 1.0), 1.0);
}
)";

std::string EglError(const char* what) {
  char buf[64];
  snprintf(buf, sizeof(buf), " (EGL error 0x%x)", eglGetError());
  return std::string(what) + buf;
}

GLuint Compile(GLenum type, const char* src, std::string* log) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char buf[2048];
    glGetShaderInfoLog(s, sizeof(buf), nullptr, buf);
    *log = buf;
    glDeleteShader(s);
    return 0;
  }
  return s;
}

}  // namespace

Status RenderOptions::Check() const {
  if (samples < 1 || samples > 16)
    return Status::InvalidArgument("render samples must be in 1..16");
  if (ambient < 0 || diffuse < 0) return Status::InvalidArgument("light strengths must be >= 0");
  if (light_direction.norm() == 0)
    return Status::InvalidArgument("light direction must be non-zero");
  return Status::Ok();
}

bool RenderResult::Covered(int x, int y) const { return std::isfinite(DepthAt(x, y)); }

struct OffscreenRenderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  GLuint program = 0;
  GLuint white_texture = 0;
  std::string name;
  // Uploaded textures by content (expression frames render the same textures many times): the
  // image's size and a checksum of its pixels. Evicted oldest first beyond kMaxCached.
  struct CachedTexture {
    int width, height, channels;
    uint64_t checksum;
    GLuint id;
  };
  static constexpr size_t kMaxCached = 8;
  std::vector<CachedTexture> cache;

  ~Impl() {
    if (display != EGL_NO_DISPLAY) {
      if (context != EGL_NO_CONTEXT) {
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
        for (const auto& c : cache) glDeleteTextures(1, &c.id);
        if (program) glDeleteProgram(program);
        if (white_texture) glDeleteTextures(1, &white_texture);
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

Status OffscreenRenderer::Create(std::unique_ptr<OffscreenRenderer>* renderer) {
  auto impl = std::make_unique<Impl>();
  impl->display =
      eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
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
  std::string log;
  GLuint vs = Compile(GL_VERTEX_SHADER, kVertexShader, &log);
  GLuint fs = vs ? Compile(GL_FRAGMENT_SHADER, kFragmentShader, &log) : 0;
  if (!vs || !fs) return Status::ProcessingError("shader compilation failed: " + log);
  impl->program = glCreateProgram();
  glAttachShader(impl->program, vs);
  glAttachShader(impl->program, fs);
  glLinkProgram(impl->program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(impl->program, GL_LINK_STATUS, &ok);
  if (!ok) return Status::ProcessingError("shader link failed");
  glGenTextures(1, &impl->white_texture);
  glBindTexture(GL_TEXTURE_2D, impl->white_texture);
  const unsigned char white[4] = {255, 255, 255, 255};
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, white);
  renderer->reset(new OffscreenRenderer(std::move(impl)));
  return Status::Ok();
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

  // Unindexed corner arrays sorted by part: every corner has its own UV (seams need no splitting).
  const Eigen::MatrixXd N =
      mesh.N.rows() == mesh.V.rows() ? mesh.N : ComputeVertexNormals(mesh.V, mesh.F);
  const bool uv = mesh.has_uvs();
  const bool colors = mesh.C.rows() == mesh.V.rows() && mesh.C.rows() > 0;
  const size_t nf = mesh.F.rows();
  std::vector<float> data;
  data.reserve(nf * 3 * 11);
  std::vector<std::pair<int, int>> ranges(mesh.parts.size(), {0, 0});  // first corner, count
  for (size_t p = 0; p < mesh.parts.size(); ++p) {
    ranges[p].first = static_cast<int>(data.size() / 11);
    for (size_t f = 0; f < nf; ++f) {
      if (mesh.face_part.size() == static_cast<int>(nf) && mesh.face_part[f] != static_cast<int>(p))
        continue;
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.F(f, k);
        for (int c = 0; c < 3; ++c) data.push_back(static_cast<float>(mesh.V(v, c)));
        for (int c = 0; c < 3; ++c) data.push_back(static_cast<float>(N(v, c)));
        data.push_back(uv ? static_cast<float>(mesh.UV(mesh.FUV(f, k), 0)) : 0.f);
        data.push_back(uv ? static_cast<float>(mesh.UV(mesh.FUV(f, k), 1)) : 0.f);
        for (int c = 0; c < 3; ++c) data.push_back(colors ? mesh.C(v, c) : 1.f);
      }
    }
    ranges[p].second = static_cast<int>(data.size() / 11) - ranges[p].first;
  }

  // Framebuffers: a multisampled one to draw into, a single-sample one to read back.
  const int samples = std::max(1, options.samples);
  GLuint fbo[2], color_rb[2], depth_rb[2];
  glGenFramebuffers(2, fbo);
  glGenRenderbuffers(2, color_rb);
  glGenRenderbuffers(2, depth_rb);
  for (int i = 0; i < 2; ++i) {
    const int n = i == 0 ? samples : 0;
    glBindRenderbuffer(GL_RENDERBUFFER, color_rb[i]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, n, GL_RGBA8, W, H);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_rb[i]);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, n, GL_DEPTH_COMPONENT32F, W, H);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo[i]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb[i]);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb[i]);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      glDeleteFramebuffers(2, fbo);
      glDeleteRenderbuffers(2, color_rb);
      glDeleteRenderbuffers(2, depth_rb);
      return Status::ProcessingError("offscreen framebuffer is incomplete");
    }
  }
  glBindFramebuffer(GL_FRAMEBUFFER, fbo[0]);
  glViewport(0, 0, W, H);
  glClearColor(options.background.x(), options.background.y(), options.background.z(), 1.f);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);

  // Near/far planes that enclose the mesh.
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  for (int v = 0; v < mesh.V.rows(); ++v) {
    const double d = camera.Depth(mesh.V.row(v).transpose());
    zmin = std::min(zmin, d);
    zmax = std::max(zmax, d);
  }
  if (!std::isfinite(zmin)) zmin = 1, zmax = 2;
  const double pad = 0.01 * (zmax - zmin) + 1e-3;
  double near_plane = zmin - pad, far_plane = zmax + pad;
  if (!camera.orthographic) near_plane = std::max(near_plane, 1e-3 * far_plane);

  GLuint vao, vbo;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, data.size() * sizeof(float), data.data(), GL_STREAM_DRAW);
  const GLsizei stride = 11 * sizeof(float);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(6 * sizeof(float)));
  glVertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(8 * sizeof(float)));
  for (int i = 0; i < 4; ++i) glEnableVertexAttribArray(i);

  glUseProgram(impl_->program);
  const Eigen::Matrix4f view = camera.ViewMatrix();
  const Eigen::Matrix4f proj = camera.ProjectionMatrix(near_plane, far_plane);
  glUniformMatrix4fv(glGetUniformLocation(impl_->program, "view"), 1, GL_FALSE, view.data());
  glUniformMatrix4fv(glGetUniformLocation(impl_->program, "projection"), 1, GL_FALSE, proj.data());
  const Eigen::Vector3f l = options.light_direction.normalized();
  glUniform3f(glGetUniformLocation(impl_->program, "light_dir"), l.x(), l.y(), l.z());
  glUniform1f(glGetUniformLocation(impl_->program, "ambient"), options.ambient);
  glUniform1f(glGetUniformLocation(impl_->program, "diffuse"), options.diffuse);
  glUniform1i(glGetUniformLocation(impl_->program, "albedo_map"), 0);
  const GLint loc_use_map = glGetUniformLocation(impl_->program, "use_map");
  const GLint loc_base = glGetUniformLocation(impl_->program, "base_color");

  std::vector<GLuint> textures(mesh.materials.size(), 0);
  glActiveTexture(GL_TEXTURE0);
  for (size_t p = 0; p < mesh.parts.size(); ++p) {
    if (ranges[p].second == 0) continue;
    const int mi = mesh.parts[p].material;
    Eigen::Vector3f base(0.8f, 0.8f, 0.8f);
    bool use_map = false;
    if (mi >= 0) {
      const Material& m = mesh.materials[mi];
      base = m.base_color;
      if (options.use_textures && uv && !m.texture.empty()) {
        if (!textures[mi]) {
          // FNV-1a over the raw float bits of every pixel: cheap next to the upload it saves.
          uint64_t sum = 1469598103934665603ull;
          const auto* bytes = reinterpret_cast<const uint32_t*>(m.texture.pixels.data());
          for (size_t i = 0; i < m.texture.pixels.size(); ++i)
            sum = (sum ^ bytes[i]) * 1099511628211ull;
          for (const auto& c : impl_->cache)
            if (c.width == m.texture.width && c.height == m.texture.height &&
                c.channels == m.texture.channels && c.checksum == sum)
              textures[mi] = c.id;
          if (!textures[mi]) {
            const Image rgb = ToRgb(m.texture);
            std::vector<unsigned char> px(static_cast<size_t>(rgb.width) * rgb.height * 3);
            // OpenGL's first row is v = 0, the bottom of the image.
            for (int y = 0; y < rgb.height; ++y)
              for (int x = 0; x < rgb.width; ++x)
                for (int c = 0; c < 3; ++c)
                  px[(static_cast<size_t>(rgb.height - 1 - y) * rgb.width + x) * 3 + c] =
                      static_cast<unsigned char>(std::lround(255.f * rgb.at(x, y, c)));
            glGenTextures(1, &textures[mi]);
            glBindTexture(GL_TEXTURE_2D, textures[mi]);
            glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, rgb.width, rgb.height, 0, GL_RGB,
                         GL_UNSIGNED_BYTE, px.data());
            glGenerateMipmap(GL_TEXTURE_2D);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
            // Texture atlases are scaled differently along u and v (the photo mosaic): without
            // anisotropic filtering the coarser mip level of the two blurs the other direction.
            glTexParameterf(GL_TEXTURE_2D, 0x84FE /* GL_TEXTURE_MAX_ANISOTROPY */, 8.f);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
            glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
            if (impl_->cache.size() >= Impl::kMaxCached) {
              const GLuint old = impl_->cache.front().id;
              for (GLuint& t : textures)
                if (t == old) t = 0;  // a material of this mesh used it: upload again if needed
              glDeleteTextures(1, &old);
              impl_->cache.erase(impl_->cache.begin());
            }
            impl_->cache.push_back(
                {m.texture.width, m.texture.height, m.texture.channels, sum, textures[mi]});
          }
        }
        glBindTexture(GL_TEXTURE_2D, textures[mi]);
        use_map = true;
      }
    }
    if (!use_map) glBindTexture(GL_TEXTURE_2D, impl_->white_texture);
    glUniform1i(loc_use_map, use_map ? 1 : 0);
    glUniform3f(loc_base, base.x(), base.y(), base.z());
    glDrawArrays(GL_TRIANGLES, ranges[p].first, ranges[p].second);
  }

  // Resolve and read back.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo[0]);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo[1]);
  glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo[1]);
  std::vector<unsigned char> rgba(static_cast<size_t>(W) * H * 4);
  std::vector<float> zbuf(static_cast<size_t>(W) * H);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  glReadPixels(0, 0, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, zbuf.data());
  const GLenum err = glGetError();

  // Textures stay uploaded in the cache (deleted with the renderer).
  glDeleteBuffers(1, &vbo);
  glDeleteVertexArrays(1, &vao);
  glDeleteFramebuffers(2, fbo);
  glDeleteRenderbuffers(2, color_rb);
  glDeleteRenderbuffers(2, depth_rb);
  if (err != GL_NO_ERROR) return Status::ProcessingError("OpenGL error " + std::to_string(err));

  result->width = W;
  result->height = H;
  result->color = Image(W, H, 3);
  result->depth.assign(static_cast<size_t>(W) * H, std::numeric_limits<float>::infinity());
  for (int y = 0; y < H; ++y) {
    const int src_row = H - 1 - y;
    for (int x = 0; x < W; ++x) {
      const size_t si = static_cast<size_t>(src_row) * W + x;
      for (int c = 0; c < 3; ++c) result->color.at(x, y, c) = rgba[si * 4 + c] / 255.f;
      const float d = zbuf[si];
      if (d < 1.f) {
        const double ndc = 2.0 * d - 1.0;
        double eye_z;
        if (camera.orthographic) {
          eye_z = 0.5 * (ndc * (far_plane - near_plane) + far_plane + near_plane);
        } else {
          eye_z = 2.0 * far_plane * near_plane /
                  (far_plane + near_plane - ndc * (far_plane - near_plane));
        }
        result->depth[static_cast<size_t>(y) * W + x] = static_cast<float>(eye_z);
      }
    }
  }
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
