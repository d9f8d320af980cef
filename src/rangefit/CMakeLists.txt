# rangefit: range scans to heads of the generic topology (paper 2.1-2.4 for range data): scan
# orientation and views, depths from the scan, the coarse DFFD fit, the fine fit and a regularized
# refinement. nanoflann kd-trees stay inside scan_index.cc.
add_library(headclone_rangefit scan_index.cc range_fit.cc)
target_include_directories(headclone_rangefit PRIVATE ${NANOFLANN_INCLUDE_DIR})
target_link_libraries(headclone_rangefit PUBLIC headclone_pipeline PRIVATE opencv_core opencv_imgproc
                      TBB::tbb)
