# viewer: the interactive expression viewer (GLFW window, Dear ImGui panel). The ImGui GLFW and
# OpenGL 3 backends are compiled from the sources Debian's libimgui-dev ships in its examples.
set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
add_library(headclone_imgui_backends STATIC ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp
                                            ${IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(headclone_imgui_backends SYSTEM PUBLIC /usr/include/imgui
                           /usr/include/imgui/backends)
target_link_libraries(headclone_imgui_backends PUBLIC PkgConfig::IMGUI glfw OpenGL::OpenGL
                      ${CMAKE_DL_LIBS})
target_compile_options(headclone_imgui_backends PRIVATE -w)  # third-party sources

add_library(headclone_viewer viewer.cc imgui_window.cc)
target_link_libraries(headclone_viewer PUBLIC headclone_animation headclone_render
                      headclone_imgui_backends)
