# rangefit: range scans to heads of the generic topology (paper 2.1-2.4 for range data), one step
# a file: scan orientation (scan_orientation.cc), views and frames (scan_views.cc), depths from
# the scan (scan_depths.cc), the fine fit (fine_fit.cc), the regularized refinement
# (surface_refinement.cc: precomputed with the fitter, solved per scan) and the generic head's
# parts as they use them (scan_topology.cc); range_fit.cc runs them (ScanFitter), the coarse
# DFFD fit and the texture through the photo pipeline. nanoflann kd-trees stay inside
# scan_index.cc, OpenCV's Delaunay inside fine_fit.cc.
add_library(headclone_rangefit scan_index.cc scan_topology.cc scan_orientation.cc scan_views.cc
            scan_depths.cc fine_fit.cc surface_refinement.cc range_fit.cc)
target_include_directories(headclone_rangefit PRIVATE ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(headclone_rangefit PUBLIC headclone_pipeline PRIVATE opencv_core opencv_imgproc
                      TBB::tbb)
