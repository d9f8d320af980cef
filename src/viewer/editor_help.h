#pragma once
// The editor window's help panel (H; viewer/editor_gui): the operator's actions, by tool (the
// table in docs/editor.md has them all). Private to the GUI module.

namespace headclone {

inline constexpr const char* kEditorHelp =
    "Photos\n"
    "  drag a point        move it (it becomes yours, pinned)\n"
    "  drag from a contour draw over it: the stretch between the\n"
    "   (Shift: from a point) stroke's ends follows the stroke\n"
    "  right click         pin / unpin the point\n"
    "  wheel, middle drag  zoom, pan\n"
    "Head\n"
    "  drag, wheel         orbit, zoom\n"
    "Relief (E: on / off)\n"
    "  drag round an area  the region (Space: a new one)\n"
    "  drag in it          push in (I) or pull out (O)\n"
    "  J, K                the brush 0.5 mm lower, higher\n"
    "Inflation (G: on / off)\n"
    "  drag round the hair the silhouette: the head's outline\n"
    "                      follows it, round in section\n"
    "  P, then drag        the profile curve: from the border\n"
    "   (or Shift+drag)    sideways to the middle, up = higher\n"
    "  L, drag round, drag a local region, then its profile\n"
    "Cross sketch (C: on / off)\n"
    "  drag two crossing   hatching lines on the surface: the\n"
    "   strokes            patch under them follows them\n"
    "  more strokes        long: reshape, short: local detail\n"
    "  Space               the next stroke starts a new sketch\n"
    "Keys\n"
    "  A  pin / unpin the selected point\n"
    "  R  rerun the snakes of its contour\n"
    "  Ctrl+Z undo   Ctrl+Y or Ctrl+Shift+Z redo\n"
    "  Ctrl+S save   F reset the views   H this help\n"
    "  Escape  select nothing\n"
    "Colours: blue yours, red..green the detector's\n"
    "confidence, grey predicted; squares are pinned.";

}  // namespace headclone
