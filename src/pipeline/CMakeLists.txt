# pipeline: the photo path from two photos to a deformed generic head.
add_library(headclone_pipeline photo_pipeline.cc head_proportions.cc)
target_link_libraries(headclone_pipeline PUBLIC headclone_core headclone_normalize headclone_features
                      headclone_points headclone_deform headclone_render
                      headclone_texture)
