# editor: the operator editor (`headclone edit`) without a window. edit_session is the editing
# logic (points, anchors, oversketching, snakes of one contour, surface edits, undo, rebuilding
# the head); inflation inflates a surface to a silhouette drawn in a view, its cross-section a
# profile curve (seeds 000, 003); relief pushes and pulls the head's surface by a region and
# strokes drawn on a photo (seed 002); hatching and cross_sketch rebuild a patch of the surface to
# crossing strokes drawn on a photo (CrossSketch, seed 001; cross_sketch_session.cc is its part of
# the session); surface_edits applies them to a head, in order; outline (inside, distance, area
# of a drawn outline), depth_window (a view's nearest and farthest surface) and membrane
# (Laplace's equation on a grid) serve them; edits_file reads and writes edits.json (replayed by `photos --edits`);
# editor_window describes the window (its layout, scripted input events, options and summary).
# The window itself, GLFW + Dear ImGui, is in the GUI module (viewer/editor_gui), which links this.
add_library(headclone_editor edit_session.cc outline.cc depth_window.cc relief.cc inflation.cc
                            membrane.cc hatching.cc cross_sketch.cc cross_sketch_session.cc
                            surface_edits.cc edits_file.cc editor_window.cc)
target_link_libraries(headclone_editor PUBLIC headclone_pipeline
                      PRIVATE nlohmann_json::nlohmann_json)
