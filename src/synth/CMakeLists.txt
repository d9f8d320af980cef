# synth: synthetic subjects with known answers (random plausible shapes of the generic head) and
# the range scans a scanner would take of them, for the tests, the benchmarks and
# `headclone demo` only; production stages never link it. room_backdrop: a room behind a studio
# render (the photo path on backgrounds that are not a backdrop); turned_mesh: a subject turned
# about an axis (pitched, rolled or turned in its photos).
add_library(headclone_synth random_subject.cc synthetic_scan.cc room_backdrop.cc turned_mesh.cc)
target_link_libraries(headclone_synth PUBLIC headclone_core headclone_deform)
