# animation: the MPAs carried to any head of the generic topology (mpa_rig, with the
# pseudo-muscles' FFD lattices in muscle_ffd), FAP streams (fap_stream) and their mapping onto the
# MPAs (fap_mapper), named expressions and visemes (expressions), timed scripts (animation_script),
# the ARKit and Oculus viseme blendshape sets made from the MPAs (blendshapes).
add_library(headclone_animation muscle_ffd.cc mpa_rig.cc fap_stream.cc fap_mapper.cc
                                expressions.cc animation_script.cc blendshapes.cc)
target_link_libraries(headclone_animation PUBLIC headclone_core)
