# render: headless OpenGL through EGL surfaceless (Mesa llvmpipe), cameras and CPU overlays.
add_library(headclone_render camera.cc mesh_drawer.cc offscreen_renderer.cc)
target_link_libraries(headclone_render PUBLIC headclone_core PRIVATE OpenGL::OpenGL OpenGL::EGL TBB::tbb)
