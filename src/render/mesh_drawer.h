#pragma once
// Draws meshes with OpenGL 3.3 core into whatever framebuffer is bound in the current context:
// the offscreen renderer's (EGL) and the viewer's window (GLFW) share it. Textured, vertex-coloured
// or plain materials, Lambert + ambient lighting, lit from both sides.

#include <cstdint>
#include <memory>
#include <vector>

#include "core/mesh.h"
#include "render/camera.h"
#include "render/offscreen_renderer.h"

namespace headclone {

/// The colour of the bound read framebuffer's lower-left w x h pixels as an RGB image, top row
/// first (OpenGL's first row is the bottom one).
Image ReadFramebufferColor(int w, int h);

class MeshDrawer {
 public:
  /// Compiles the shaders in the current context. Destroy the drawer with that context current.
  static Status Create(std::unique_ptr<MeshDrawer>* drawer);
  ~MeshDrawer();
  MeshDrawer(const MeshDrawer&) = delete;
  MeshDrawer& operator=(const MeshDrawer&) = delete;

  /// Draws `mesh` seen by `camera` into the bound framebuffer (the caller sets the viewport and
  /// clears). Returns the near and far planes it used (for depth read-back).
  void Draw(const Mesh& mesh, const Camera& camera, const RenderOptions& options,
            double* near_plane, double* far_plane);

 private:
  MeshDrawer() = default;
  /// The OpenGL texture of `texture`: the cached one of the same content, or a new upload (left
  /// bound). An upload beyond kMaxCached deletes the oldest cached texture and zeroes its id in
  /// `mesh_textures` (the ids the mesh being drawn has so far, by material), so that a material
  /// that used it uploads it again.
  unsigned Texture(const Image& texture, std::vector<unsigned>* mesh_textures);
  unsigned program_ = 0;
  unsigned white_texture_ = 0;
  // Uploaded textures by content: size plus a sampled checksum of the pixels, so that frames of
  // an animation do not upload the same texture again. Evicted oldest first beyond kMaxCached.
  struct CachedTexture {
    int width, height, channels;
    uint64_t checksum;
    unsigned id;
  };
  static constexpr size_t kMaxCached = 8;
  std::vector<CachedTexture> cache_;
};

}  // namespace headclone
