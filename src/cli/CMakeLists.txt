# cli: the one headclone binary; each subcommand in its own file.
add_executable(headclone main.cc cmd_info.cc cmd_convert.cc cmd_render.cc)
target_compile_definitions(headclone PRIVATE HEADCLONE_VERSION="${PROJECT_VERSION}")
target_link_libraries(headclone PRIVATE headclone_core headclone_render CLI11::CLI11
                      nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt)
set_target_properties(headclone PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
