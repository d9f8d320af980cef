# editor: the operator editor (`headclone edit`) without a window. edit_session is the editing
# logic (points, anchors, oversketching, snakes of one contour, reliefs, undo, rebuilding the
# head); relief pushes and pulls the head's surface by a region and strokes drawn on a photo
# (seed 002); edits_file reads and writes edits.json (the reliefs, replayed by `photos --edits`);
# editor_window describes the window (its layout, scripted input events, options and summary).
# The window itself, GLFW + Dear ImGui, is in the GUI module (viewer/editor_gui), which links this.
add_library(headclone_editor edit_session.cc relief.cc edits_file.cc editor_window.cc)
target_link_libraries(headclone_editor PUBLIC headclone_pipeline
                      PRIVATE nlohmann_json::nlohmann_json)
