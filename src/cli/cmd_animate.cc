// headclone animate HEAD --fap FILE | --script FILE -o DIR: expression playback, rendered offscreen
// to PNG frames (and a video), plus a glb with the clip.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <fcntl.h>
#include <unistd.h>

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
// temporary file beside it, renamed into place when complete and removed otherwise. The codec
// follows the extension: .mp4 H.264 and .webm VP9 (what browsers play; through OpenCV's FFmpeg
// backend, libx264 and libvpx on Debian), .avi Motion JPEG.
class VideoFile {
 public:
  ~VideoFile() {
    if (!tmp_.empty()) {
      writer_.release();
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }

  // `out`: the frames' folder, made before the video is opened (the video may go into it);
  // `size`: the frames' width and height.
  static Status CheckName(const std::string& path, const std::string& out, int size) {
    const std::string ext = fs::path(path).extension().string();
    if (ext != ".mp4" && ext != ".webm" && ext != ".avi")
      return Status::InvalidArgument(path + ": the video must be .mp4, .webm or .avi");
    if (ext == ".mp4" && size % 2)
      return Status::InvalidArgument(path + ": H.264 needs an even frame size (--size)");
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
    const std::string ext = p.extension().string();
    bool opened = false;
    if (ext == ".avi") {
      opened = writer_.open(tmp_.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                            cv::Size(width, height));
    } else if (ext == ".mp4") {
      opened =
          writer_.open(tmp_.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                       fps, cv::Size(width, height));
    } else {
      // WebM has no codec tags, so OpenCV warns about any fourcc before it takes VP9: stderr is
      // muted for the call.
      const int saved = dup(2), null = ::open("/dev/null", O_WRONLY);
      if (saved >= 0 && null >= 0) dup2(null, 2);
      opened =
          writer_.open(tmp_.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('V', 'P', '9', '0'),
                       fps, cv::Size(width, height));
      if (saved >= 0 && null >= 0) dup2(saved, 2);
      if (saved >= 0) close(saved);
      if (null >= 0) close(null);
    }
    if (!opened) {
      const char* codec = ext == ".mp4" ? "H.264" : ext == ".webm" ? "VP9" : "Motion JPEG";
      return Status::OutputError(fmt::format(
          "{}: cannot open a {} video writer (OpenCV's FFmpeg backend without its encoder?)", path,
          codec));
    }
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
// On a terminal (without --quiet), one line on stderr rewritten in place: what the command is
// doing, then the frames rendered so far. Cleared before the command's own messages.
class StatusLine {
 public:
  explicit StatusLine(bool quiet) : on_(!quiet && isatty(STDERR_FILENO)) {}
  ~StatusLine() { Clear(); }
  void Show(const std::string& text) {
    if (!on_) return;
    std::fprintf(stderr, "\r\033[K%s", text.c_str());
    std::fflush(stderr);
    shown_ = true;
  }
  void Clear() {
    if (!shown_) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  bool on_, shown_ = false;
};
// Every frame of `in` rendered offscreen into args.out (frame_NNNN.png) and, with args.video,
// the video; the frame being rendered on `status`.
Status RenderFrames(const AnimationInput& in, const AnimateArgs& args, View view,
                    StatusLine* status) {
  std::unique_ptr<OffscreenRenderer> renderer;
  Status s = OffscreenRenderer::Create(&renderer);
  if (!s.ok()) return s;
  const Camera cam = FrameBox(ComputeBoundingBox(in.head.V), view, args.size, args.size, 1.1);
  Mesh frame = in.head;
  frame.morph_targets.clear();
  VideoFile video;
  if (!args.video.empty() && !(s = video.Open(args.video, in.fps, args.size, args.size)).ok())
    return s;
  for (int f = 0; f < in.weights.rows(); ++f) {
    status->Show(fmt::format("rendering frame {} of {}", f + 1, in.weights.rows()));
    in.rig.Evaluate(in.weights.row(f).transpose(), &frame.V);
    frame.N.resize(0, 3);
    RenderResult rr;
    if (!(s = renderer->Render(frame, cam, RenderOptions(), &rr)).ok()) return s;
    const std::string name = fmt::format("frame_{:04d}.png", f);
    if (!(s = WriteImage((fs::path(args.out) / name).string(), rr.color)).ok()) return s;
    if (!args.video.empty()) video.Write(rr.color);
  }
  return args.video.empty() ? Status::Ok() : video.Finish();
}

// animation.glb in the folder `out`: the head with one morph target per MPA and the clip of their
// weights.
Status WriteClip(const AnimationInput& in, const std::string& out) {
  Mesh clip = in.head;
  if (clip.morph_targets.empty()) clip.morph_targets = in.rig.MorphTargets();
  clip.animations = {
      MpaClip(in.rig, in.weights, in.fps, clip.morph_targets, fs::path(in.source).stem().string())};
  MeshWriteOptions wo;
  wo.texture_names_from_materials = true;
  return WriteMesh((fs::path(out) / "animation.glb").string(), clip, wo);
}

// The animate command once parsed: the head and its expressions read, the frames (and the video)
// rendered, animation.glb written.
int RunAnimate(const Context& ctx, const AnimateArgs& args) {
  if (args.fap.empty() == args.script.empty())
    return Fail(ctx, Status::InvalidArgument("give --fap FILE or --script FILE"));
  View view;
  if (!ParseView(args.view, &view))
    return Fail(ctx, Status::InvalidArgument("unknown view '" + args.view + "'"));
  Status s;
  if (!args.video.empty() && !(s = VideoFile::CheckName(args.video, args.out, args.size)).ok())
    return Fail(ctx, s);
  StatusLine status(ctx.flags.quiet);
  auto fail = [&](const Status& failed) {
    status.Clear();
    return Fail(ctx, failed);
  };
  status.Show("reading " + args.head + " and building its MPA rig ...");
  AnimationInput in;
  if (!(s = LoadAnimationInput(args.head, args.fap, args.script, args.fps, &in)).ok())
    return fail(s);
  const double pixels = static_cast<double>(in.weights.rows()) * args.size * args.size;
  if (pixels > kMaxAnimationPixels) {
    return fail(Status::InvalidArgument(
        fmt::format("{} frames of {} px are {:.3g} pixels to render, more than {:.3g}: "
                    "choose a smaller --size or --fps",
                    in.weights.rows(), args.size, pixels, kMaxAnimationPixels)));
  }
  if (!(s = MakeOutputFolder(args.out)).ok()) return fail(s);
  if (!(s = RenderFrames(in, args, view, &status)).ok()) return fail(s);
  status.Show("writing animation.glb ...");
  if (!(s = WriteClip(in, args.out)).ok()) return fail(s);
  status.Clear();
  const Eigen::Index frames = in.weights.rows();
  spdlog::info("wrote {} frames ({:.1f} s at {} fps) and animation.glb into {}", frames,
               frames / in.fps, in.fps, args.out);
  PrintJson(ctx, {{"frames", frames},
                  {"fps", in.fps},
                  {"seconds", frames / in.fps},
                  {"mpas", in.rig.num_mpas()},
                  {"outputs", {"frame_0000.png ...", "animation.glb"}},
                  {"video", args.video}});
  return static_cast<int>(kExitOk);
}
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
  cmd->add_option("--view", args->view,
                  "front, side or left (the subject's left), right, three-quarter, back")
      ->check(CLI::IsMember({"front", "side", "left", "right", "three-quarter", "back"}))
      ->capture_default_str();
  cmd->add_option("--fps", args->fps,
                  "Frames per second (default: the stream's own rate; scripts 25)")
      ->check(FiniteRange(1.0, 240.0));
  cmd->add_option("--video", args->video,
                  "Also write the frames as a video: .mp4 (H.264), .webm (VP9) or .avi (MJPEG)");
  cmd->callback([&ctx, args]() { ctx.run = [&ctx, args]() { return RunAnimate(ctx, *args); }; });
}

}  // namespace headclone::cli
