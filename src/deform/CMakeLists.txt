# deform: the Dirichlet free-form deformation (CGAL inside dirichlet_ffd.cc only) and the
# restoration of rigid parts, closed eyes and mouths sealed and the lids kept in front of the eyeballs;
# the silhouette fit of the head's outlines onto photo silhouettes (OpenCV rasterizes and measures
# distances there).
add_library(headclone_deform dirichlet_ffd.cc restore_parts.cc opening_seal.cc lid_clearance.cc
            head_fitter.cc silhouette_fit.cc)
target_link_libraries(headclone_deform PUBLIC headclone_core Eigen3::Eigen PRIVATE CGAL::CGAL
                      opencv_core opencv_imgproc opencv_imgcodecs cholmod)
# CHOLMOD (SuiteSparse, which Ceres brings): the silhouette fit's sparse Cholesky, supernodal.
target_include_directories(headclone_deform PRIVATE /usr/include/suitesparse)
