#animation : MPAs carried to any head of the generic topology, FAP streams, expressions, scripts.
add_library(headclone_animation animation.cc)
    target_link_libraries(headclone_animation PUBLIC headclone_core)
