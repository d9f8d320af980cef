# pipeline: the photo path from two photos to a deformed generic head (photo_pipeline.cc), the
# head's proportions (head_proportions.cc), the photos' silhouettes for the silhouette fit
# (photo_silhouettes.cc), the frames as the photos' pixels see the head (pixel_frame.cc) and the file of the calibration on the generic head's
# own photos (calibration_file.cc; tools/make_calibration writes it at build time).
add_library(headclone_pipeline photo_pipeline.cc head_proportions.cc photo_silhouettes.cc
            pixel_frame.cc calibration_file.cc)
target_link_libraries(headclone_pipeline PUBLIC headclone_core headclone_normalize headclone_features
                      headclone_points headclone_deform headclone_render
                      headclone_texture PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog)
target_compile_definitions(headclone_pipeline PRIVATE
  HEADCLONE_CALIBRATION_FILE="${HEADCLONE_CALIBRATION_FILE}")
