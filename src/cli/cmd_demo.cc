// headclone demo: the whole photo path on a known subject made without any input, with the
// shape error against the truth.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <iostream>

#include "cli/command.h"
#include "core/atomic_file.h"
#include "eval/shape_error.h"
#include "jobs/head_outputs.h"
#include "render/studio_photos.h"
#include "synth/random_subject.h"

namespace headclone::cli {

namespace {
struct DemoArgs {
  std::string out = "demo";
  unsigned seed = 1;
  int size = 1024;
};

// MeasureShapeError as {"median", "p90", "max"}.
nlohmann::json ShapeErrorJson(const GenericHead& head, const Eigen::MatrixXd& a,
                              const Eigen::MatrixXd& b) {
  const ShapeError e = MeasureShapeError(head, a, b);
  return {{"median", e.median}, {"p90", e.p90}, {"max", e.max}};
}
}  // namespace

void RegisterDemo(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "demo",
      "Make a known synthetic subject, photograph it, clone it from the photos, report the error");
  cmd->footer(
      "Example:\n  headclone demo --out demo/ --seed 3\n\n"
      "The subject is the generic head deformed by a random plausible shape; its front and\n"
      "side photos are rendered; the photo path runs on them and the result is compared with\n"
      "the subject (vertex distances after scale and translation, in mm).");
  cmd->add_option("--out", args->out, "Output folder")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Which subject")->capture_default_str();
  cmd->add_option("--size", args->size, "Photo size in pixels")
      ->check(CLI::Range(256, 4096))
      ->capture_default_str();
  cmd->callback([&ctx, args]() {
    ctx.run = [&ctx, args]() {
      GenericHead head;
      Status s = LoadGenericHead(DefaultGenericModelsFolder(), &head);
      if (!s.ok()) return Fail(ctx, s);
      SubjectGenerator generator;
      if (!(s = SubjectGenerator::Create(head, &generator)).ok()) return Fail(ctx, s);
      RandomSubject subject;
      if (!(s = generator.Make(args->seed, RandomSubjectOptions(), &subject)).ok())
        return Fail(ctx, s);
      std::unique_ptr<PhotoPipeline> pipeline;
      if (!(s = PhotoPipeline::Create(head, PhotoPipelineOptions(), &pipeline)).ok())
        return Fail(ctx, s);
      OffscreenRenderer* renderer = pipeline->renderer();
      SubjectPhotos photos;
      if (!(s = RenderSubjectPhotos(renderer, subject.mesh, args->size, &photos)).ok())
        return Fail(ctx, s);
      if (!(s = MakeOutputFolder(args->out)).ok()) return Fail(ctx, s);
      if (!(s = WriteImage(args->out + "/subject_front.png", photos.front)).ok())
        return Fail(ctx, s);
      if (!(s = WriteImage(args->out + "/subject_side.png", photos.side)).ok()) return Fail(ctx, s);
      PhotoHead result;
      if (!(s = pipeline->Run(photos.front, photos.side, &result)).ok()) return Fail(ctx, s);
      // Front detection against the truth: the subject's feature points through the camera.
      nlohmann::json detection = nlohmann::json::object();
      std::vector<double> errs;
      for (size_t i = 0; i < head.points.size(); ++i) {
        const ViewPoint& d = result.features.points[i].front;
        if (!d.seen || d.source == PointSource::kWireframe) continue;
        const Eigen::Vector2d truth =
            photos.front_camera.Project(subject.feature_points.row(i).transpose());
        const double e = (d.px - truth).norm();
        errs.push_back(e);
        detection[head.points[i].name] = {{"error_px", std::round(e * 100) / 100},
                                          {"source", PointSourceName(d.source)}};
      }
      std::sort(errs.begin(), errs.end());
      const nlohmann::json fitted = ShapeErrorJson(head, result.mesh.V, subject.mesh.V);
      const nlohmann::json generic = ShapeErrorJson(head, head.mesh.V, subject.mesh.V);
      nlohmann::json extra{{"demo", {{"seed", args->seed}, {"modes", subject.modes}}},
                           {"front_detection_error_px",
                            {{"median", errs.empty() ? 0.0 : errs[errs.size() / 2]},
                             {"p90", errs.empty() ? 0.0 : errs[errs.size() * 9 / 10]},
                             {"points", detection}}},
                           {"shape_error_mm", {{"fitted", fitted}, {"generic_head", generic}}}};
      nlohmann::json report;
      s = WriteHeadOutputs(args->out, head, result, renderer, HeadOutputOptions(), extra, &report);
      if (!s.ok()) return Fail(ctx, s);
      if (!ctx.flags.json) {
        std::cout << fmt::format(
            "demo subject {}: shape error after the photo path  median {:.2f} mm, p90 {:.2f} mm\n"
            "                 the generic head, unfitted       median {:.2f} mm, p90 {:.2f} mm\n"
            "outputs in {}/ (subject_front.png, subject_side.png, head.glb, preview.png, "
            "report.json)\n",
            args->seed, fitted["median"].get<double>(), fitted["p90"].get<double>(),
            generic["median"].get<double>(), generic["p90"].get<double>(), args->out);
      }
      PrintJson(ctx, report);
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace headclone::cli
