// headclone render MESH -o PNG: a shaded (textured) picture of a mesh, rendered offscreen.
#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "core/mesh_io.h"
#include "render/offscreen_renderer.h"

namespace headclone::cli {

namespace {
struct RenderArgs {
  std::string mesh, out;
  std::string view = "front";
  int size = 768;
  bool perspective = false;
  bool no_texture = false;
  bool unlit = false;
  int samples = 4;
};
}  // namespace

void RegisterRender(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render a mesh offscreen to an image");
  cmd->footer(
      "Example:\n  headclone render head.glb -o front.png --view three-quarter --size 1024");
  cmd->add_option("mesh", args->mesh, "Mesh to render (.wrl .iv .obj .glb)")->required();
  cmd->add_option("-o,--output", args->out, "Image to write (.png .jpg .tif)")->required();
  cmd->add_option("--view", args->view,
                  "front, side or left (the subject's left), right, three-quarter, back")
      ->check(CLI::IsMember({"front", "side", "left", "right", "three-quarter", "back"}))
      ->capture_default_str();
  cmd->add_option("--size", args->size, "Image width and height in pixels")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  cmd->add_flag("--perspective", args->perspective, "Perspective instead of orthographic camera");
  cmd->add_flag("--no-texture", args->no_texture, "Draw base colours only");
  cmd->add_flag("--unlit", args->unlit,
                "No shading: the colours and textures as they are (checking a texture)");
  cmd->add_option("--samples", args->samples, "Anti-aliasing samples")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  cmd->callback([&ctx, args]() {
    ctx.run = [&ctx, args]() {
      Mesh mesh;
      Status s = ReadMesh(args->mesh, &mesh);
      if (!s.ok()) return Fail(ctx, s);
      if (mesh.num_faces() == 0) {
        return Fail(ctx, Status::InputError(args->mesh + ": has no triangles to render"));
      }
      View view;
      ParseView(args->view, &view);
      const Camera cam = FrameBox(ComputeBoundingBox(mesh.V), view, args->size, args->size, 1.15,
                                  args->perspective);
      std::unique_ptr<OffscreenRenderer> renderer;
      s = OffscreenRenderer::Create(&renderer);
      if (!s.ok()) return Fail(ctx, s);
      spdlog::debug("renderer: {}", renderer->RendererName());
      RenderOptions ro;
      ro.use_textures = !args->no_texture;
      if (args->unlit) ro.ambient = 1, ro.diffuse = 0;
      ro.samples = args->samples;
      RenderResult result;
      s = renderer->Render(mesh, cam, ro, &result);
      if (!s.ok()) return Fail(ctx, s);
      s = WriteImage(args->out, result.color);
      if (!s.ok()) return Fail(ctx, s);
      int covered = 0;
      for (float d : result.depth) covered += std::isfinite(d);
      spdlog::info("wrote {} ({}x{}, {} view)", args->out, args->size, args->size, args->view);
      PrintJson(ctx, {{"input", args->mesh},
                      {"output", args->out},
                      {"view", args->view},
                      {"size", args->size},
                      {"covered_pixels", covered},
                      {"renderer", renderer->RendererName()}});
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace headclone::cli
