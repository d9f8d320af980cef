# synth: synthetic subjects and their photos, with known answers, for the tests and the demo.
add_library(headclone_synth random_subject.cc subject_photos.cc shape_error.cc)
target_link_libraries(headclone_synth PUBLIC headclone_core headclone_deform headclone_render headclone_points)
