#pragma once
// The operator editor's window (`headclone edit`), described without a GUI library: where the
// two normalized photos and the head are (the layout, with each photo's zoom), the recorded input
// events of scripted runs (tests, the screenshots in docs/editor.md), the window's options and
// what a run reports. The window itself (GLFW + Dear ImGui around an EditSession: the photos with
// the contours and points over them, the head rebuilt on a second thread after each change) is
// RunEditor in the GUI module, viewer/editor_gui.h.

#include <functional>
#include <string>
#include <vector>

#include "editor/edit_session.h"

namespace headclone {

/// Per photo panel: magnification about the panel's centre and the photo pixel shown there.
struct PhotoZoom {
  double zoom = 1;
  Eigen::Vector2d center{-1, -1};  ///< photo pixels; negative: the photo's centre
};

/// Where things are in the window (pixels, y down): the front photo, the side photo and the
/// head in three columns above the status line; with no side photo, two columns.
struct EditorLayout {
  struct Panel {
    double x = 0, y = 0, w = 0, h = 0;
    bool Contains(const Eigen::Vector2d& p) const {
      return p.x() >= x && p.x() < x + w && p.y() >= y && p.y() < y + h;
    }
  };
  Panel front, side, head;
  double front_scale = 1, side_scale = 1;  ///< window pixels per photo pixel
  Eigen::Vector2d front_origin = Eigen::Vector2d::Zero(),
                  side_origin = Eigen::Vector2d::Zero();  ///< where photo pixel (0, 0) is
  Eigen::Vector2d ToScreen(View view, const Eigen::Vector2d& px) const;
  Eigen::Vector2d ToPhoto(View view, const Eigen::Vector2d& screen) const;
};
constexpr int kEditorStatusHeight = 26;  ///< the status line at the bottom
EditorLayout MakeEditorLayout(int width, int height, int front_width, int front_height,
                              int side_width, int side_height, const PhotoZoom& front_zoom = {},
                              const PhotoZoom& side_zoom = {});

/// One recorded input event for a scripted run. The pointer's position and buttons hold until
/// changed; a key is pressed for one frame.
struct ScriptEvent {
  enum class Kind { kMouse, kPress, kRelease, kKey, kWheel };
  static constexpr int kEscape = 27;
  int frame = 0;
  Kind kind = Kind::kMouse;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< kMouse: window pixels
  int button = 0;                    ///< kPress/kRelease: 0 left, 1 right, 2 middle
  int key = 0;                       ///< kKey: a letter 'A'..'Z', ' ' (Space) or kEscape
  bool ctrl = false, shift = false;  ///< kKey modifiers
  double wheel = 0;                  ///< kWheel: notches (up positive)
};

/// Reads a script: a JSON array of {"frame": N, and one of "mouse": [x, y], "press": "left" |
/// "right" | "middle", "release": ..., "key": "S" (a letter, "Escape", "Space"; with "ctrl" and
/// "shift" flags), "wheel": notches}. Frames must not decrease. Errors name the file and entry.
Status ReadEditorScript(const std::string& path, std::vector<ScriptEvent>* events);

struct EditorWindowOptions {
  int width = 1600, height = 720;
  bool vsync = true;
  /// Scripted runs: these events, then stop after max_frames (0: when the window closes),
  /// waiting for the head's rebuild and any save to finish before the last frame, which is
  /// written to `screenshot` (PNG) if set.
  std::vector<ScriptEvent> script;
  int max_frames = 0;
  std::string screenshot;
  /// Writes the outputs (Ctrl+S, the Save button) of EditSession::Finalize on the state of the
  /// moment (`state`: its features and reliefs, for edits.json); runs on a second thread (give it
  /// its own offscreen renderer). `message`: what it wrote.
  std::function<Status(const PhotoHead& result, const EditState& state, std::string* message)> save;
};

struct EditorSummary {
  int frames = 0;
  double seconds = 0;
  int edits = 0;  ///< frames on which the features changed (a drag counts once a frame)
  int saves = 0;
  Status last_save;
  /// Seconds from a change of the features to its head on screen, one per rebuild that caught
  /// up with the edits.
  std::vector<double> update_seconds;
  std::vector<std::string> messages;  ///< what the status line said, in order
};

}  // namespace headclone
