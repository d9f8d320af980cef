#features : structured snakes on Sobel edge potentials, coarse to fine(paper 2.2).
add_library(headclone_features structured_snake.cc)
    target_link_libraries(headclone_features PUBLIC headclone_core Eigen3::Eigen)
