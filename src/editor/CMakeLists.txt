# editor: the operator editor (`headclone edit`). edit_session is the editing logic (points,
# anchors, oversketching, snakes of one contour, undo, rebuilding the head), without a window;
# editor_window is the GLFW + Dear ImGui window around it.
add_library(headclone_editor edit_session.cc editor_window.cc)
target_link_libraries(headclone_editor PUBLIC headclone_pipeline
                      PRIVATE headclone_viewer nlohmann_json::nlohmann_json)
