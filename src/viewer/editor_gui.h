#pragma once
// The operator editor's window (`headclone edit`): GLFW + Dear ImGui around an EditSession. The
// two normalized photos side by side with the contours and points over them (colour by
// confidence), and the current head (textured, orbit and zoom), rebuilt on a second thread after
// each change. Needs a display (Xvfb in tests: `xvfb-run -a`). Scripted runs feed the recorded
// events of EditorWindowOptions::script through the same input path the mouse takes. The layout,
// the script, the options and the summary are in editor/editor_window.h.

#include "editor/edit_session.h"
#include "editor/editor_window.h"

namespace headclone {

/// Whether a window can be opened here (an X display GLFW can use): checked before the models
/// load, so that a missing display is reported at once.
bool EditorDisplayAvailable();

/// Opens the window and runs until it is closed (or max_frames).
Status RunEditor(EditSession* session, const EditorWindowOptions& options, EditorSummary* summary);

}  // namespace headclone
