# deform: the Dirichlet free-form deformation (CGAL inside dirichlet_ffd.cc only) and the
# restoration of rigid parts, closed eyes and mouths sealed and the lids kept in front of the eyeballs.
add_library(headclone_deform dirichlet_ffd.cc restore_parts.cc opening_seal.cc lid_clearance.cc
            head_fitter.cc)
target_link_libraries(headclone_deform PUBLIC headclone_core Eigen3::Eigen PRIVATE CGAL::CGAL)
