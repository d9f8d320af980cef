# texture: the photo clone's texture (paper 2.4). photo_texture.cc runs the steps texture/mosaic.h
# lists, one file each: layout and texture coordinates, texel cover, silhouette masks, side-photo
# warp, pull-push fill, seam colour match, cross-blend, multiresolution mosaic (its pyramids on
# windows of columns: column_pyramid.cc), textured mesh, measures; and the eyes tinted to the
# photo's iris (iris_tint.cc).
add_library(headclone_texture photo_texture.cc mosaic_layout.cc texel_cover.cc silhouette_mask.cc
            side_warp.cc pull_push_fill.cc seam_colour_match.cc cross_blend.cc
            multiresolution_mosaic.cc column_pyramid.cc textured_mesh.cc mosaic_measures.cc iris_tint.cc)
target_link_libraries(headclone_texture PUBLIC headclone_core headclone_normalize headclone_points PRIVATE TBB::tbb)
