# viewer: the GUI module, every window of headclone: the interactive expression viewer
# (`headclone view`, viewer) and the operator editor's window (`headclone edit`, editor_gui, its
# photo panels in editor_photo_panel, its help text in editor_help.h), both
# on the one window class (imgui_window: GLFW, an OpenGL 3.3 context, Dear ImGui, the mesh
# drawer). GLFW, ImGui and OpenGL are PRIVATE here: the public headers (viewer.h, editor_gui.h)
# name none of them, and no other module includes them. The editor's window lives here, not in
# editor/, because it is made of ImGui widget and draw-list calls (toolbar, photos with contours
# and points, status line): wrapping those for the editor would re-expose ImGui under other names.
# So this module sits above editor/ (the editing logic and the window's layout, scripted input and
# options, none of which needs a GUI library), and only the cli links it.
# The ImGui GLFW and OpenGL 3 backends are compiled from the sources Debian's libimgui-dev ships in
# its examples.
set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
add_library(headclone_imgui_backends STATIC ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp
                                            ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(headclone_imgui_backends SYSTEM PUBLIC /usr/include/imgui
                           /usr/include/imgui/backends)
target_link_libraries(headclone_imgui_backends PUBLIC PkgConfig::IMGUI glfw OpenGL::OpenGL
                      ${CMAKE_DL_LIBS})
target_compile_options(headclone_imgui_backends PRIVATE -w)  # third-party sources

add_library(headclone_viewer imgui_window.cc viewer.cc editor_gui.cc editor_photo_panel.cc)
target_link_libraries(headclone_viewer PUBLIC headclone_animation headclone_editor
                      PRIVATE headclone_render headclone_imgui_backends)
