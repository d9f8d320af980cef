# features: structured snakes on Sobel edge potentials, coarse to fine (structured_snake.cc), and
# the automatic detection of the feature points on the normalized photos (paper 2.2): landmarks,
# silhouettes and the fitted wireframes (photo_features.cc), closed eyes (eye_aperture.cc), the contour snakes
# (contour_snakes.cc), and features.json read back (features_json.cc).
add_library(headclone_features structured_snake.cc eye_aperture.cc photo_features.cc contour_snakes.cc
            features_json.cc)
# render: for its View (a point's view of the two photos).
target_link_libraries(headclone_features PUBLIC headclone_core headclone_render headclone_normalize
                      headclone_points Eigen3::Eigen)
