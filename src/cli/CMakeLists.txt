# cli: the one headclone binary; each subcommand in its own file, which parses its flags, calls
# the stages or a job (src/jobs) and prints.
add_executable(headclone main.cc command.cc cmd_info.cc cmd_convert.cc cmd_render.cc cmd_photos.cc cmd_demo.cc
                         cmd_animate.cc cmd_view.cc cmd_edit.cc animation_input.cc cmd_scan.cc
                         cmd_batch.cc cmd_web.cc cmd_completion.cc)
target_compile_definitions(headclone PRIVATE HEADCLONE_VERSION="${PROJECT_VERSION}")
target_link_libraries(headclone PRIVATE headclone_core headclone_render headclone_pipeline headclone_synth headclone_eval headclone_animation headclone_viewer headclone_rangefit headclone_editor headclone_jobs
                      opencv_core opencv_videoio CLI11::CLI11
                      nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt TBB::tbb)
set_target_properties(headclone PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The bash completion script, from the binary's own command line definition (cmd_completion.cc);
# cmake/Install.cmake installs it.
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/completions/headclone
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/completions
  COMMAND sh -c "\"$1\" completion bash > \"$2\"" sh $<TARGET_FILE:headclone>
          ${PROJECT_BINARY_DIR}/completions/headclone
  DEPENDS headclone
  COMMENT "Writing the bash completion of headclone"
  VERBATIM)
add_custom_target(bash_completion ALL DEPENDS ${PROJECT_BINARY_DIR}/completions/headclone)
