# editor: the operator editor (`headclone edit`) without a window. edit_session is the editing
# logic (points, anchors, oversketching, snakes of one contour, surface edits, undo, rebuilding
# the head); inflation inflates a surface to a silhouette drawn in a view, its cross-section a
# profile curve (seeds 000, 003); relief pushes and pulls the head's surface by a region and
# strokes drawn on a photo (seed 002); surface_edits applies both to a head, in order; outline
# (inside, distance, area of a drawn outline) and depth_window (a view's nearest and farthest
# surface) serve them; edits_file reads and writes edits.json (replayed by `photos --edits`);
# editor_window describes the window (its layout, scripted input events, options and summary).
# The window itself, GLFW + Dear ImGui, is in the GUI module (viewer/editor_gui), which links this.
add_library(headclone_editor edit_session.cc outline.cc depth_window.cc relief.cc inflation.cc
                            membrane.cc hatching.cc cross_sketch.cc cross_sketch_session.cc
                            surface_edits.cc edits_file.cc editor_window.cc)
target_link_libraries(headclone_editor PUBLIC headclone_pipeline
                      PRIVATE nlohmann_json::nlohmann_json)
