#include "render/mesh_drawer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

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
layout(location = 0) out vec4 frag;
layout(location = 1) out vec4 frag_albedo;  // unlit, for a second attachment when there is one
void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;  // lit from both sides: open scans and eye openings
  vec3 albedo = base_color * v_color;
  if (use_map == 1) albedo *= texture(albedo_map, v_uv).rgb;
  float lambert = max(dot(n, normalize(light_dir)), 0.0);
  frag = vec4(clamp(albedo * (ambient + diffuse * lambert), 0.0, 1.0), 1.0);
  frag_albedo = vec4(clamp(albedo, 0.0, 1.0), 1.0);
}
)";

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

// A mesh as unindexed corners, every corner with its own UV (seams need no splitting): 11 floats
// a corner (position, normal, UV, colour), the faces grouped by part (in order within each).
struct CornerArrays {
  std::vector<float> data;                  // 33 floats a face
  std::vector<std::pair<int, int>> ranges;  // per part: first corner, corner count
};

// The faces in drawing order: grouped by part, in order within each, with each part's range of
// corners in `ranges` (#parts). A mesh without a part per face: every part draws every face.
std::vector<int> FacesByPart(const Mesh& mesh, std::vector<std::pair<int, int>>* ranges) {
  const size_t nf = mesh.F.rows();
  std::vector<int> order;
  ranges->assign(mesh.parts.size(), {0, 0});
  if (mesh.face_part.size() == static_cast<int>(nf)) {
    std::vector<int> first(mesh.parts.size() + 1, 0);
    for (size_t f = 0; f < nf; ++f) {
      const int p = mesh.face_part[f];
      if (p >= 0 && p < static_cast<int>(mesh.parts.size())) ++first[p + 1];
    }
    for (size_t p = 0; p < mesh.parts.size(); ++p) first[p + 1] += first[p];
    order.resize(first.back());
    std::vector<int> next(first.begin(), first.end() - 1);
    for (size_t f = 0; f < nf; ++f) {
      const int p = mesh.face_part[f];
      if (p >= 0 && p < static_cast<int>(mesh.parts.size())) order[next[p]++] = static_cast<int>(f);
    }
    for (size_t p = 0; p < mesh.parts.size(); ++p)
      (*ranges)[p] = {3 * first[p], 3 * (first[p + 1] - first[p])};
  } else {
    order.resize(nf);
    for (size_t f = 0; f < nf; ++f) order[f] = static_cast<int>(f);
    for (auto& r : *ranges) r = {0, static_cast<int>(3 * nf)};
  }
  return order;
}

// The corner arrays, written in parallel.
CornerArrays MakeCornerArrays(const Mesh& mesh) {
  const Eigen::MatrixXd N =
      mesh.N.rows() == mesh.V.rows() ? mesh.N : ComputeVertexNormals(mesh.V, mesh.F);
  const bool uv = mesh.has_uvs();
  const bool colors = mesh.C.rows() == mesh.V.rows() && mesh.C.rows() > 0;
  CornerArrays corners;
  const std::vector<int> order = FacesByPart(mesh, &corners.ranges);
  corners.data.resize(order.size() * 3 * 11);
  tbb::parallel_for(size_t{0}, order.size(), [&](size_t i) {
    const int f = order[i];
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k);
      float* d = corners.data.data() + (3 * i + k) * 11;
      for (int c = 0; c < 3; ++c) d[c] = static_cast<float>(mesh.V(v, c));
      for (int c = 0; c < 3; ++c) d[3 + c] = static_cast<float>(N(v, c));
      d[6] = uv ? static_cast<float>(mesh.UV(mesh.FUV(f, k), 0)) : 0.f;
      d[7] = uv ? static_cast<float>(mesh.UV(mesh.FUV(f, k), 1)) : 0.f;
      for (int c = 0; c < 3; ++c) d[8 + c] = colors ? mesh.C(v, c) : 1.f;
    }
  });
  return corners;
}

// Near and far planes that enclose the mesh seen by the camera.
void EnclosingPlanes(const Mesh& mesh, const Camera& camera, double* near_plane,
                     double* far_plane) {
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  for (int v = 0; v < mesh.V.rows(); ++v) {
    const double d = camera.Depth(mesh.V.row(v).transpose());
    zmin = std::min(zmin, d);
    zmax = std::max(zmax, d);
  }
  if (!std::isfinite(zmin)) zmin = 1, zmax = 2;
  const double pad = 0.01 * (zmax - zmin) + 1e-3;
  *near_plane = zmin - pad, *far_plane = zmax + pad;
  if (!camera.orthographic) *near_plane = std::max(*near_plane, 1e-3 * *far_plane);
}

// Uploads the corner arrays into a new vertex buffer of a new vertex array, left bound, with the
// shader's four attributes pointing into it.
void BindCornerArrays(const std::vector<float>& data, GLuint* vao, GLuint* vbo) {
  glGenVertexArrays(1, vao);
  glBindVertexArray(*vao);
  glGenBuffers(1, vbo);
  glBindBuffer(GL_ARRAY_BUFFER, *vbo);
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
}

// The uniforms every part shares: the camera's view and projection, the light, the texture unit.
void SetViewAndLight(GLuint program, const Camera& camera, const RenderOptions& options,
                     double near_plane, double far_plane) {
  const Eigen::Matrix4f view = camera.ViewMatrix();
  const Eigen::Matrix4f proj = camera.ProjectionMatrix(near_plane, far_plane);
  glUniformMatrix4fv(glGetUniformLocation(program, "view"), 1, GL_FALSE, view.data());
  glUniformMatrix4fv(glGetUniformLocation(program, "projection"), 1, GL_FALSE, proj.data());
  const Eigen::Vector3f l = options.light_direction.normalized();
  glUniform3f(glGetUniformLocation(program, "light_dir"), l.x(), l.y(), l.z());
  glUniform1f(glGetUniformLocation(program, "ambient"), options.ambient);
  glUniform1f(glGetUniformLocation(program, "diffuse"), options.diffuse);
  glUniform1i(glGetUniformLocation(program, "albedo_map"), 0);
}

// FNV-1a over the buffer's address and the raw float bits of every 61st value (a prime stride:
// every channel and row is sampled): cheap enough for every frame of the viewer. A texture edited
// in place only at unsampled values would be missed; headclone replaces textures, it does not
// edit them.
uint64_t TextureChecksum(const Image& t) {
  uint64_t sum = 1469598103934665603ull;
  const auto* bytes = reinterpret_cast<const uint32_t*>(t.pixels.data());
  sum = (sum ^ reinterpret_cast<uintptr_t>(bytes)) * 1099511628211ull;
  for (size_t i = 0; i < t.pixels.size(); i += 61) sum = (sum ^ bytes[i]) * 1099511628211ull;
  return sum;
}

// A new mipmapped RGB texture of the image, left bound.
GLuint UploadTexture(const Image& t) {
  std::vector<unsigned char> px(static_cast<size_t>(t.width) * t.height * 3);
  // RGB bytes (grey repeated). OpenGL's first row is v = 0, the bottom of the image.
  tbb::parallel_for(0, t.height, [&](int y) {
    const float* in = &t.pixels[static_cast<size_t>(y) * t.width * t.channels];
    unsigned char* out = &px[static_cast<size_t>(t.height - 1 - y) * t.width * 3];
    for (int x = 0; x < t.width; ++x)
      for (int c = 0; c < 3; ++c)
        out[3 * x + c] = ToByte(in[x * t.channels + (t.channels == 1 ? 0 : c)]);
  });
  GLuint id;
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, t.width, t.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
               px.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return id;
}

}  // namespace

Image ReadFramebufferColor(int w, int h) {
  std::vector<unsigned char> rgba(static_cast<size_t>(w) * h * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  Image out(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        out.at(x, y, c) = rgba[(static_cast<size_t>(h - 1 - y) * w + x) * 4 + c] / 255.f;
  return out;
}

Status MeshDrawer::Create(std::unique_ptr<MeshDrawer>* drawer) {
  std::unique_ptr<MeshDrawer> d(new MeshDrawer);
  std::string log;
  GLuint vs = Compile(GL_VERTEX_SHADER, kVertexShader, &log);
  GLuint fs = vs ? Compile(GL_FRAGMENT_SHADER, kFragmentShader, &log) : 0;
  if (!vs || !fs) return Status::ProcessingError("shader compilation failed: " + log);
  d->program_ = glCreateProgram();
  glAttachShader(d->program_, vs);
  glAttachShader(d->program_, fs);
  glLinkProgram(d->program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(d->program_, GL_LINK_STATUS, &ok);
  if (!ok) return Status::ProcessingError("shader link failed");
  glGenTextures(1, &d->white_texture_);
  glBindTexture(GL_TEXTURE_2D, d->white_texture_);
  const unsigned char white[4] = {255, 255, 255, 255};
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, white);
  *drawer = std::move(d);
  return Status::Ok();
}

MeshDrawer::~MeshDrawer() {
  for (const auto& c : cache_) glDeleteTextures(1, &c.id);
  if (white_texture_) glDeleteTextures(1, &white_texture_);
  if (program_) glDeleteProgram(program_);
}

void MeshDrawer::Draw(const Mesh& mesh, const Camera& camera, const RenderOptions& options,
                      double* near_out, double* far_out) {
  const CornerArrays corners = MakeCornerArrays(mesh);
  double near_plane, far_plane;
  EnclosingPlanes(mesh, camera, &near_plane, &far_plane);
  GLuint vao, vbo;
  BindCornerArrays(corners.data, &vao, &vbo);
  if (options.cull_back_faces) {
    glEnable(GL_CULL_FACE);
    glFrontFace(GL_CCW);
    glCullFace(GL_BACK);
  } else {
    glDisable(GL_CULL_FACE);
  }
  glUseProgram(program_);
  SetViewAndLight(program_, camera, options, near_plane, far_plane);
  const GLint loc_use_map = glGetUniformLocation(program_, "use_map");
  const GLint loc_base = glGetUniformLocation(program_, "base_color");

  std::vector<GLuint> textures(mesh.materials.size(), 0);
  glActiveTexture(GL_TEXTURE0);
  for (size_t p = 0; p < mesh.parts.size(); ++p) {
    if (corners.ranges[p].second == 0) continue;
    const int mi = mesh.parts[p].material;
    Eigen::Vector3f base(0.8f, 0.8f, 0.8f);
    bool use_map = false;
    if (mi >= 0) {
      const Material& m = mesh.materials[mi];
      base = m.base_color;
      if (options.use_textures && mesh.has_uvs() && !m.texture.empty()) {
        if (!textures[mi]) textures[mi] = Texture(m.texture, &textures);
        glBindTexture(GL_TEXTURE_2D, textures[mi]);
        // Texture atlases are scaled differently along u and v (the photo mosaic): without
        // anisotropic filtering the coarser mip level of the two blurs the other direction.
        glTexParameterf(GL_TEXTURE_2D, 0x84FE /* GL_TEXTURE_MAX_ANISOTROPY */,
                        static_cast<float>(options.max_anisotropy));
        use_map = true;
      }
    }
    if (!use_map) glBindTexture(GL_TEXTURE_2D, white_texture_);
    glUniform1i(loc_use_map, use_map ? 1 : 0);
    glUniform3f(loc_base, base.x(), base.y(), base.z());
    glDrawArrays(GL_TRIANGLES, corners.ranges[p].first, corners.ranges[p].second);
  }

  glDeleteBuffers(1, &vbo);
  glDeleteVertexArrays(1, &vao);
  *near_out = near_plane;
  *far_out = far_plane;
}

unsigned MeshDrawer::Texture(const Image& texture, std::vector<unsigned>* mesh_textures) {
  const uint64_t sum = TextureChecksum(texture);
  GLuint id = 0;
  for (const auto& c : cache_)
    if (c.width == texture.width && c.height == texture.height && c.channels == texture.channels &&
        c.checksum == sum)
      id = c.id;
  if (id) return id;
  id = UploadTexture(texture);
  if (cache_.size() >= kMaxCached) {
    const GLuint old = cache_.front().id;
    for (GLuint& t : *mesh_textures)
      if (t == old) t = 0;  // a material of this mesh used it: upload again if needed
    glDeleteTextures(1, &old);
    cache_.erase(cache_.begin());
  }
  cache_.push_back({texture.width, texture.height, texture.channels, sum, id});
  return id;
}

}  // namespace headclone
