#pragma once
// The interactive expression viewer (`headclone view`): a GLFW window with the head (orbit and
// zoom), playback of a FAP stream or script (play, pause, scrub, loop) and a slider for every MPA.
// The playback state is plain data (Playback) so that tests drive it without a window; the window
// itself needs a display (Xvfb in tests: `xvfb-run -a`).

#include <string>

#include "animation/mpa_rig.h"
#include "core/mesh.h"

namespace headclone {

/// What the viewer plays: a clip of MPA intensities (frames by MPAs at `fps`), or nothing (the
/// sliders pose the head).
struct Playback {
  Eigen::MatrixXd clip;
  double fps = 25;
  double time = 0;  ///< seconds into the clip
  bool playing = false;
  bool loop = true;
  Eigen::VectorXd manual;  ///< the sliders' intensities (used while paused or without a clip)

  double length() const { return clip.rows() > 0 ? (clip.rows() - 1) / fps : 0; }
  /// Moves the time on by `dt` seconds while playing (wrapping or stopping at the end).
  void Advance(double dt);
  /// The intensities to show now: the clip's frame at `time` while playing (or scrubbed), else
  /// the sliders.
  Eigen::VectorXd Current() const;
};

struct ViewerOptions {
  int width = 1280, height = 800;
  /// Scripted runs (tests, screenshots for docs): stop after this many frames (0: run until the
  /// window closes) and save the last frame to `screenshot` (PNG) if set.
  int max_frames = 0;
  std::string screenshot;
  bool start_playing = true;
  bool vsync = true;
};

struct ViewerSummary {
  int frames = 0;
  double seconds = 0;
  double fps() const { return seconds > 0 ? frames / seconds : 0; }
};

/// Opens the window and runs until it is closed (or max_frames). `head` is drawn through `rig`.
Status RunViewer(const Mesh& head, const MpaRig& rig, Playback playback,
                 const ViewerOptions& options, ViewerSummary* summary);

}  // namespace headclone
