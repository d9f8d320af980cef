// headclone photos --front F --side S --out DIR: two photos of one person -> their head.
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "cli/command.h"
#include "editor/edits_file.h"
#include "jobs/head_outputs.h"
#include "jobs/photo_cameras.h"

namespace headclone::cli {

namespace {
struct PhotosArgs {
  std::string front, side, out, features, edits;
  std::optional<double> focal_mm;
  PhotoPipelineOptions pipeline;
  HeadOutputOptions output;
};
}  // namespace

void RegisterPhotos(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<PhotosArgs>();
  CLI::App* cmd = app.add_subcommand(
      "photos", "Make a head from a front photo and (optionally) a profile photo");
  cmd->footer(
      "Example:\n  headclone photos --front front.jpg --side side.jpg --out clone/\n\n"
      "Writes head.glb (texture embedded), head.wrl, head.iv, head.obj + head.mtl (referencing\n"
      "texture.jpg beside them), features.json, report.json and preview.png into the folder.\n"
      "Without --side the depth comes from the typical-face relation (report.json warns).\n"
      "Semi-automatic: edit DIR/features.json (move a point, set its \"source\" to \"operator\"),\n"
      "then rerun with --features DIR/features.json: only the later stages run again.");
  cmd->add_option("--front", args->front, "Front photo (JPEG, PNG, TIFF)")->required();
  cmd->add_option("--side", args->side,
                  "Profile photo, either side (mirrored when it faces right)");
  cmd->add_option("--out", args->out, "Output folder")->required();
  cmd->add_option("--features", args->features,
                  "Reuse a features.json (edited: set a moved point's \"source\" to \"operator\"); "
                  "detection is skipped");
  cmd->add_option(
      "--edits", args->edits,
      "Replay the surface edits (inflations, cross sketches, reliefs) of an edits.json (`headclone "
      "edit` saves one beside "
      "features.json) on the head; written into the folder too");
  cmd->add_option("--focal-mm", args->focal_mm,
                  "Undo a pinhole camera's perspective (first order): its 35 mm-equivalent "
                  "focal length for both photos, in mm; 0: orthographic. Default: each photo's "
                  "EXIF focal length, orthographic when it has none (report.json says which)")
      ->check(CLI::Range(0.0, 2000.0));
  cmd->add_flag("--require-side", args->pipeline.normalize.require_side,
                "Refuse the pair (exit 3) when the side photo's profile cannot be read; by "
                "default it is left out with a warning and the depth is predicted");
  cmd->add_option("--texture-size", args->pipeline.texture.size,
                  "Width and height of texture.jpg in pixels")
      ->check(CLI::Range(256, 8192))
      ->capture_default_str();
  cmd->add_option("--texture-quality", args->output.jpeg_quality, "JPEG quality of texture.jpg")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  AddBlendshapesOption(cmd, &args->output.blendshapes);
  cmd->callback([&ctx, args]() {
    ctx.run = [&ctx, args]() {
      Status s = args->output.Check();
      if (!s.ok()) return Fail(ctx, s);
      GenericHead head;
      if (!(s = LoadGenericHead(DefaultGenericModelsFolder(), &head)).ok()) return Fail(ctx, s);
      Image front, side;
      if (!(s = ReadImage(args->front, &front)).ok()) return Fail(ctx, s);
      if (!args->side.empty() && !(s = ReadImage(args->side, &side)).ok()) return Fail(ctx, s);
      SurfaceEdits edits;
      if (!args->edits.empty() && !(s = ReadEditsJson(args->edits, &edits)).ok())
        return Fail(ctx, s);
      PhotoCameraChoice cameras;
      s = ChoosePhotoCameras(args->front, args->side, args->focal_mm, &cameras);
      if (!s.ok()) return Fail(ctx, s);
      args->pipeline.cameras = cameras.cameras;
      std::unique_ptr<PhotoPipeline> pipeline;
      if (!(s = PhotoPipeline::Create(head, args->pipeline, &pipeline)).ok()) return Fail(ctx, s);
      PhotoHead result;
      PhotoInput failed = PhotoInput::kFront;
      if (!args->features.empty()) {
        DetectedFeatures given;
        if (!(s = ReadFeaturesJson(args->features, head, &given)).ok()) return Fail(ctx, s);
        s = pipeline->RunWithFeatures(front, side, given, &result, &failed);
      } else {
        s = pipeline->Run(front, side, &result, &failed);
      }
      // The operator's surface edits, on the head as the editor's save makes it.
      if (s.ok() && !edits.empty() &&
          !(s = ApplySurfaceEdits(head, edits, InflationOptions(), ReliefOptions(),
                                  CrossSketchOptions(), &result))
               .ok())
        return Fail(ctx, Status(s.code(), args->edits + ": " + s.message()));
      if (!s.ok()) {
        const std::string& which = failed == PhotoInput::kSide       ? args->side
                                   : failed == PhotoInput::kFeatures ? args->features
                                                                     : args->front;
        return Fail(ctx, Status(s.code(), which + ": " + s.message()));
      }
      for (const auto& w : result.warnings) spdlog::warn("{}", w);
      nlohmann::json report;
      nlohmann::json extra{{"front", args->front}, {"side", args->side}};
      extra["cameras"] = cameras.report;
      s = WriteHeadOutputs(args->out, head, result, pipeline->renderer(), args->output, extra,
                           &report);
      if (s.ok() && !args->edits.empty()) s = WriteEditsJson(args->out + "/edits.json", edits);
      if (!s.ok()) return Fail(ctx, s);
      spdlog::info("wrote {} ({}{})", args->out, fmt::join(kHeadOutputFiles, ", "),
                   args->edits.empty() ? "" : ", edits.json");
      PrintJson(ctx, report);
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace headclone::cli
