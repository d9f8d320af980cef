#pragma once
// The editor window's photo panels (viewer/editor_gui): a normalized photo with the view's
// contours and feature points, the relief region and its strokes, the inflations' silhouettes
// and local regions, the cross sketches' strokes, and the stroke being drawn. ImGui draw-list calls, private to the GUI module.

#include <imgui.h>

#include "editor/edit_session.h"
#include "editor/editor_window.h"

namespace headclone {

/// Draws the photo `img` (uploaded as `texture`) of view `v` in its panel, with what the session
/// shows over it.
void DrawEditorPhotoPanel(ImDrawList* dl, const EditorLayout& layout, const EditSession& session,
                          View v, ImTextureID texture, const Image& img);

}  // namespace headclone
