# Programs that build the project's own models. The generic head is generated deterministically
# and its files are committed in generic_models/; `cmake --build build --target generic_models`
# regenerates them.
add_executable(make_generic_head make_generic_head.cc)
target_link_libraries(make_generic_head PRIVATE headclone_core)
add_custom_target(generic_models
  COMMAND make_generic_head ${PROJECT_SOURCE_DIR}/generic_models
  DEPENDS make_generic_head
  COMMENT "Regenerating generic_models/ (commit the result)")

add_executable(render_generic_head_docs render_generic_head_docs.cc)
target_link_libraries(render_generic_head_docs PRIVATE headclone_core headclone_render)
add_custom_target(generic_head_docs
  COMMAND render_generic_head_docs ${PROJECT_SOURCE_DIR}/generic_models ${PROJECT_SOURCE_DIR}/docs/images
  DEPENDS render_generic_head_docs
  COMMENT "Rendering docs/images/generic_head_*.png")
