# points: 3D feature points from the two views (paper 2.3) and the global similarity.
add_library(headclone_points feature_points_3d.cc)
target_link_libraries(headclone_points PUBLIC headclone_core)
