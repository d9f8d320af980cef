// headclone animate HEAD --fap FILE | --script FILE -o DIR: expression playback, rendered offscreen
// to PNG frames (and a video), plus a glb with the clip.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "cli/animation_input.h"
#include "cli/command.h"
#include "core/atomic_file.h"
#include "core/mesh_io.h"
#include "render/offscreen_renderer.h"

namespace headclone::cli {
namespace fs = std::filesystem;

namespace {
struct AnimateArgs {
  std::string head, fap, script, out, video, view = "front";
  int size = 512;
  double fps = 0;
};

// Pixels one run may render (frames x size x size): 4,096 frames at 2048 px, 65,536 at 512.
constexpr double kMaxAnimationPixels = 17179869184.0;  // 2^34

// A video written frame by frame as the frames are rendered (no frame is kept in memory) into a
// temporary file beside it, renamed into place when complete and removed otherwise.
class VideoFile {
 public:
  ~VideoFile() {
    if (!tmp_.empty()) {
      writer_.release();
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }

  // `out`: the frames' folder, made before the video is opened (the video may go into it).
  static Status CheckName(const std::string& path, const std::string& out) {
    const std::string ext = fs::path(path).extension().string();
    if (ext != ".mp4" && ext != ".avi")
      return Status::InvalidArgument(path + ": the video must be .mp4 or .avi");
    std::error_code ec;
    const fs::path parent = fs::path(path).parent_path();
    const bool into_out =
        (parent / "").lexically_normal() == (fs::path(out) / "").lexically_normal();
    if (!parent.empty() && !into_out && !fs::is_directory(parent, ec))
      return Status::OutputError(path + ": folder '" + parent.string() + "' does not exist");
    if (fs::is_directory(path, ec)) return Status::OutputError(path + ": is a folder");
    return Status::Ok();
  }

  // (CheckName first.)
  Status Open(const std::string& path, double fps, int width, int height) {
    const fs::path p(path);
    path_ = path;
    tmp_ = p.parent_path() / ("." + p.stem().string() + ".partial" + p.extension().string());
    const int fourcc = p.extension() == ".mp4" ? cv::VideoWriter::fourcc('m', 'p', '4', 'v')
                                               : cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    if (!writer_.open(tmp_.string(), fourcc, fps, cv::Size(width, height)))
      return Status::OutputError(path + ": cannot open a video writer");
    return Status::Ok();
  }

  void Write(const Image& im) {
    bgr_.create(im.height, im.width, CV_8UC3);
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x)
        for (int c = 0; c < 3; ++c) bgr_.at<cv::Vec3b>(y, x)[2 - c] = ToByte(im.at(x, y, c));
    writer_.write(bgr_);
  }

  Status Finish() {
    writer_.release();
    std::error_code ec;
    fs::rename(tmp_, path_, ec);
    if (ec) return Status::OutputError(path_ + ": cannot be written: " + ec.message());
    tmp_.clear();
    return Status::Ok();
  }

 private:
  std::string path_;
  fs::path tmp_;
  cv::VideoWriter writer_;
  cv::Mat bgr_;
};
}  // namespace

void RegisterAnimate(CLI::App& app, Context& ctx) {
  auto args = std::make_shared<AnimateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "animate", "Play an MPEG-4 FAP stream or an expression script on a head, offscreen");
  cmd->footer(
      "Examples:\n"
      "  headclone animate clone/ --fap joy.fap -o joy/ --video joy/joy.mp4\n"
      "  headclone animate clone/head.glb --script smile.txt -o smile/ --view three-quarter\n\n"
      "HEAD: a folder written by photos (its head.wrl), a model of the generic topology, or a\n"
      "glb carrying one morph target per MPA. Writes frame_0000.png ... into the folder, and\n"
      "animation.glb: the head with its MPA morph targets and the clip of their weights.\n"
      "Script lines: START DURATION TARGET INTENSITY [EASING] (docs/animation.md).");
  cmd->add_option("head", args->head, "Head folder or model file")->required();
  auto* fap = cmd->add_option("--fap", args->fap, "MPEG-4 FAP text stream (.fap)");
  auto* script = cmd->add_option("--script", args->script, "Timed expression script");
  fap->excludes(script);
  cmd->add_option("-o,--out", args->out, "Output folder")->required();
  cmd->add_option("--size", args->size, "Frame width and height in pixels")
      ->check(CLI::Range(64, 4096))
      ->capture_default_str();
  cmd->add_option("--view", args->view, "front, side, right, three-quarter or back")
      ->capture_default_str();
  cmd->add_option("--fps", args->fps,
                  "Frames per second (default: the stream's own rate; scripts 25)")
      ->check(FiniteRange(1.0, 240.0));
  cmd->add_option("--video", args->video, "Also write the frames as a video (.mp4 or .avi)");
  cmd->callback([&ctx, args]() {
    ctx.run = [&ctx, args]() {
      if (args->fap.empty() == args->script.empty())
        return Fail(ctx, Status::InvalidArgument("give --fap FILE or --script FILE"));
      View view;
      if (!ParseView(args->view, &view))
        return Fail(ctx, Status::InvalidArgument("unknown view '" + args->view + "'"));
      Status s;
      if (!args->video.empty() && !(s = VideoFile::CheckName(args->video, args->out)).ok())
        return Fail(ctx, s);
      AnimationInput in;
      if (!(s = LoadAnimationInput(args->head, args->fap, args->script, args->fps, &in)).ok())
        return Fail(ctx, s);
      const double pixels = static_cast<double>(in.weights.rows()) * args->size * args->size;
      if (pixels > kMaxAnimationPixels) {
        return Fail(ctx, Status::InvalidArgument(fmt::format(
                             "{} frames of {} px are {:.3g} pixels to render, more than {:.3g}: "
                             "choose a smaller --size or --fps",
                             in.weights.rows(), args->size, pixels, kMaxAnimationPixels)));
      }
      const Mesh& head = in.head;
      const MpaRig& rig = in.rig;
      const Eigen::MatrixXd& weights = in.weights;
      const double fps = in.fps;
      const std::string& source = in.source;
      if (!(s = MakeOutputFolder(args->out)).ok()) return Fail(ctx, s);
      std::unique_ptr<OffscreenRenderer> renderer;
      if (!(s = OffscreenRenderer::Create(&renderer)).ok()) return Fail(ctx, s);
      const Camera cam = FrameBox(ComputeBoundingBox(head.V), view, args->size, args->size, 1.1);
      Mesh frame = head;
      frame.morph_targets.clear();
      VideoFile video;
      if (!args->video.empty() && !(s = video.Open(args->video, fps, args->size, args->size)).ok())
        return Fail(ctx, s);
      for (int f = 0; f < weights.rows(); ++f) {
        rig.Evaluate(weights.row(f).transpose(), &frame.V);
        frame.N.resize(0, 3);
        RenderResult rr;
        if (!(s = renderer->Render(frame, cam, RenderOptions(), &rr)).ok()) return Fail(ctx, s);
        const std::string name = fmt::format("frame_{:04d}.png", f);
        if (!(s = WriteImage((fs::path(args->out) / name).string(), rr.color)).ok())
          return Fail(ctx, s);
        if (!args->video.empty()) video.Write(rr.color);
      }
      if (!args->video.empty() && !(s = video.Finish()).ok()) return Fail(ctx, s);
      // The head with one morph target per MPA and the clip of their weights.
      Mesh clip = head;
      if (clip.morph_targets.empty()) clip.morph_targets = rig.MorphTargets();
      clip.animations = {
          MpaClip(rig, weights, fps, clip.morph_targets, fs::path(source).stem().string())};
      MeshWriteOptions wo;
      wo.texture_names_from_materials = true;
      if (!(s = WriteMesh((fs::path(args->out) / "animation.glb").string(), clip, wo)).ok())
        return Fail(ctx, s);
      spdlog::info("wrote {} frames ({:.1f} s at {} fps) and animation.glb into {}", weights.rows(),
                   weights.rows() / fps, fps, args->out);
      PrintJson(ctx, {{"frames", weights.rows()},
                      {"fps", fps},
                      {"seconds", weights.rows() / fps},
                      {"mpas", rig.num_mpas()},
                      {"outputs", {"frame_0000.png ...", "animation.glb"}},
                      {"video", args->video}});
      return static_cast<int>(kExitOk);
    };
  });
}

}  // namespace headclone::cli
