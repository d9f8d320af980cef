# eval: measuring a head against a known answer (shape error against a subject), for the tests,
# the benchmarks and `headclone demo`; production stages never link it.
add_library(headclone_eval shape_error.cc)
target_link_libraries(headclone_eval PUBLIC headclone_core headclone_points)
