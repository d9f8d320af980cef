# render: headless OpenGL through EGL surfaceless (Mesa llvmpipe), cameras, CPU overlays and the
# studio photos (the set-up the detectors are calibrated with and the scan views are rendered in).
add_library(headclone_render camera.cc mesh_drawer.cc offscreen_renderer.cc studio_photos.cc)
target_link_libraries(headclone_render PUBLIC headclone_core PRIVATE OpenGL::OpenGL OpenGL::EGL TBB::tbb)
