#pragma once
// Headless OpenGL rendering through EGL surfaceless (Mesa llvmpipe; no display needed): a
// textured (or vertex-coloured, or plain) mesh with Lambert + ambient lighting, to an RGB image
// and a depth map. Used for previews, for tests, and to render scans and expression frames.

#include <memory>

#include "core/image.h"
#include "core/mesh.h"
#include "render/camera.h"

namespace headclone {

struct RenderOptions {
  Eigen::Vector3f background{1.f, 1.f, 1.f};  ///< RGB in [0,1]
  float ambient = 0.3f;                       ///< ambient term added to the diffuse term
  float diffuse = 0.8f;                       ///< strength of the directional light
  /// Light direction toward the light in camera coordinates (x right, y up, z toward the viewer).
  Eigen::Vector3f light_direction{-0.55f, 0.5f, 0.8f};
  bool use_textures = true;  ///< false: draw every material in its base colour
  /// MSAA samples; 1 disables anti-aliasing. Other counts the driver lacks are rounded up to the
  /// next it has (llvmpipe has 4 only).
  int samples = 4;
  /// Anisotropic texture filtering (1 = off). Sharper photo textures; costly on llvmpipe, so the
  /// interactive viewer turns it down.
  int max_anisotropy = 8;
  /// Leave out triangles facing away from the camera (counter-clockwise seen from outside):
  /// an open scan seen from the side then shows backdrop, not its own inside.
  bool cull_back_faces = false;
  /// Also read back the unlit colour (the albedo: base colour x vertex colour x texture) of the
  /// same pass into RenderResult::albedo.
  bool albedo = false;

  Status Check() const;
};

struct RenderResult {
  Image color;               ///< width x height RGB
  Image albedo;              ///< the unlit colour, when RenderOptions::albedo asked for it
  std::vector<float> depth;  ///< width * height distances from the camera plane; +inf = background
  int width = 0, height = 0;
  float DepthAt(int x, int y) const { return depth[static_cast<size_t>(y) * width + x]; }
  bool Covered(int x, int y) const;
};

/// Owns an EGL context and framebuffer; create once, render many times from the same thread.
class OffscreenRenderer {
 public:
  /// Creates a renderer on EGL display `display` (0 <= display < Displays()); fails with a
  /// readable message when no EGL/OpenGL is available.
  static Status Create(std::unique_ptr<OffscreenRenderer>* renderer, int display = 0);
  /// How many EGL displays renderers can be spread over: 1 (the surfaceless platform's), or 2
  /// when Mesa's software EGL device is there too. Each display is a Mesa screen with a
  /// rasterizer of its own (LP_NUM_THREADS threads, read when the display's first renderer is
  /// made): renders of renderers on one display queue for its rasterizer, those on two displays
  /// run side by side. Images are the same on every display.
  static int Displays();
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Renders `mesh` as seen by `camera` (its width/height set the image size).
  Status Render(const Mesh& mesh, const Camera& camera, const RenderOptions& options,
                RenderResult* result);

  /// "Mesa llvmpipe ..." etc., for logs.
  std::string RendererName() const;

 private:
  struct Impl;
  explicit OffscreenRenderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Leaves no EGL context current on the calling thread (renderers make theirs current again when
/// they render): call it before a window's context is made current on the same thread.
void ReleaseOffscreenContext();

// CPU drawing on top of images (feature points, contours) for previews and docs.
void DrawDisc(Image* image, const Eigen::Vector2d& center, double radius,
              const Eigen::Vector3f& color);
void DrawLine(Image* image, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width,
              const Eigen::Vector3f& color);
/// Pastes images side by side (same height: smaller ones are padded with `background`).
Image HorizontalConcat(const std::vector<Image>& images, const Eigen::Vector3f& background);
/// Stacks images top to bottom (narrower ones are padded on the right with `background`).
Image VerticalConcat(const std::vector<Image>& images, const Eigen::Vector3f& background);

}  // namespace headclone
