# features: structured snakes on Sobel edge potentials, coarse to fine, and the automatic
# detection of the feature points on the normalized photos (paper 2.2).
add_library(headclone_features structured_snake.cc photo_features.cc)
target_link_libraries(headclone_features PUBLIC headclone_core headclone_normalize headclone_points
                      Eigen3::Eigen)
