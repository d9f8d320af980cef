# texture: the photo clone's texture (side-photo warp, multiresolution mosaic, texture coordinates).
add_library(headclone_texture photo_texture.cc)
target_link_libraries(headclone_texture PUBLIC headclone_core headclone_normalize headclone_points PRIVATE TBB::tbb)
