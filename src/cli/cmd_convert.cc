// headclone convert IN OUT: between .wrl, .iv, .obj and .glb, textures carried along.
#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "core/mesh_io.h"
#include "jobs/head_outputs.h"

namespace headclone::cli {

namespace {
struct ConvertArgs {
  std::string in, out;
  bool merge_parts = false;
  bool mpa_targets = false;
  HeadOutputOptions targets;  // its blendshape set, with --blendshapes
  CLI::Option* blendshapes = nullptr;
  std::string texture_format = "png";
  int jpeg_quality = 92;
};
}  // namespace

void RegisterConvert(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = app.add_subcommand("convert", "Convert a mesh between .wrl, .iv, .obj and .glb");
  cmd->footer(
      "Example:\n  headclone convert scan.wrl scan.glb\n"
      "  headclone convert head.glb head.obj --texture-format jpeg\n"
      "  headclone convert generic_models/generic_head.wrl generic.glb --mpa-targets\n"
      "  headclone convert clone/head.wrl clone_arkit.glb --blendshapes arkit");
  cmd->add_option("input", args->in, "Mesh to read (.wrl .iv .obj .glb)")->required();
  cmd->add_option("output", args->out, "Mesh to write (.wrl .iv .obj .glb)")->required();
  cmd->add_flag("--merge-parts", args->merge_parts, "Merge all shapes/groups into one part");
  cmd->add_flag("--mpa-targets", args->mpa_targets,
                "Add one morph target per MPA (input of the generic head's topology, .glb output)");
  args->blendshapes = AddBlendshapesOption(cmd, &args->targets.blendshapes);
  args->blendshapes->description(
      "Add morph targets (input of the generic head's topology, .glb output): mpa (as "
      "--mpa-targets) or arkit (the MPAs, the ARKit blendshapes and the Oculus visemes)");
  cmd->add_option("--texture-format", args->texture_format, "Texture files written: png or jpeg")
      ->check(CLI::IsMember({"png", "jpeg"}))
      ->capture_default_str();
  cmd->add_option("--jpeg-quality", args->jpeg_quality, "JPEG quality for jpeg textures")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->callback([&ctx, args]() {
    ctx.run = [&ctx, args]() {
      Mesh mesh;
      MeshReadOptions ro;
      ro.merge_parts = args->merge_parts;
      Status s = ReadMesh(args->in, &mesh, ro);
      if (!s.ok()) return Fail(ctx, s);
      if (args->mpa_targets || args->blendshapes->count() > 0) {
        if (args->merge_parts)
          return Fail(ctx, Status::InvalidArgument(
                               "--mpa-targets and --blendshapes exclude --merge-parts"));
        GenericHead generic;
        if (!(s = LoadGenericHead(DefaultGenericModelsFolder(), &generic)).ok())
          return Fail(ctx, s);
        if (!(s = HeadMorphTargets(generic, mesh, args->targets, &mesh.morph_targets)).ok())
          return Fail(ctx, Status::InputError(args->in + ": " + s.message()));
      }
      MeshWriteOptions wo;
      wo.texture_format = args->texture_format;
      wo.jpeg_quality = args->jpeg_quality;
      s = WriteMesh(args->out, mesh, wo);
      if (!s.ok()) return Fail(ctx, s);
      spdlog::info("wrote {} ({} vertices, {} triangles)", args->out, mesh.num_vertices(),
                   mesh.num_faces());
      PrintJson(ctx, {{"input", args->in},
                      {"output", args->out},
                      {"vertices", mesh.num_vertices()},
                      {"triangles", mesh.num_faces()},
                      {"uvs", mesh.has_uvs()},
                      {"textured", mesh.has_texture()},
                      {"morph_targets", mesh.morph_targets.size()}});
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace headclone::cli
