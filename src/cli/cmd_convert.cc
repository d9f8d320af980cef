// headclone convert IN OUT: between .wrl, .iv, .obj and .glb, textures carried along.
#include <spdlog/spdlog.h>

#include "animation/mpa_rig.h"
#include "cli/command.h"
#include "core/mesh_io.h"

namespace headclone::cli {

namespace {
struct ConvertArgs {
  std::string in, out;
  bool merge_parts = false;
  bool mpa_targets = false;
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
      "  headclone convert generic_models/generic_head.wrl generic.glb --mpa-targets");
  cmd->add_option("input", args->in, "Mesh to read (.wrl .iv .obj .glb)")->required();
  cmd->add_option("output", args->out, "Mesh to write (.wrl .iv .obj .glb)")->required();
  cmd->add_flag("--merge-parts", args->merge_parts, "Merge all shapes/groups into one part");
  cmd->add_flag("--mpa-targets", args->mpa_targets,
                "Add one morph target per MPA (input of the generic head's topology, .glb output)");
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
      if (args->mpa_targets) {
        if (args->merge_parts)
          return Fail(ctx, Status::InvalidArgument("--mpa-targets and --merge-parts exclude "
                                                   "each other"));
        GenericHead generic;
        if (!(s = LoadGenericHead(DefaultGenericModelsFolder(), &generic)).ok())
          return Fail(ctx, s);
        MpaRig rig;
        if (!(s = MpaRig::Create(generic, mesh, &rig)).ok())
          return Fail(ctx, Status::InputError(args->in + ": " + s.message()));
        mesh.morph_targets = rig.MorphTargets();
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
