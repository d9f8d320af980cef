# GoogleTest suite through CTest; tests/ mirrors src/. Tests build their inputs with the synthetic
# fixtures in support/; the ones that read ../shared/data skip with a message when it is absent.
include(GoogleTest)

add_library(headclone_test_support STATIC support/fixtures.cc)
target_include_directories(headclone_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(headclone_test_support PUBLIC
  HEADCLONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HEADCLONE_BINARY="$<TARGET_FILE:headclone>")
target_link_libraries(headclone_test_support PUBLIC headclone_core GTest::gtest GTest::gtest_main
                      nlohmann_json::nlohmann_json)

function(headclone_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE headclone_test_support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
endfunction()

headclone_test(core_test core/mesh_test.cc core/image_io_test.cc core/mesh_io_test.cc
               core/vrml_io_test.cc core/mesh_checks_test.cc core/generic_head_test.cc
               core/pyramid_test.cc core/gltf_validator_test.cc core/hostile_input_test.cc
               core/units_test.cc core/gltf_names_test.cc)
target_compile_definitions(core_test PRIVATE
  HEADCLONE_MAKE_GENERIC_HEAD="$<TARGET_FILE:make_generic_head>")
add_dependencies(core_test make_generic_head)
target_link_libraries(core_test PRIVATE PkgConfig::OIIO nlohmann_json::nlohmann_json)  # EXIF/CMYK inputs

headclone_test(render_test render/offscreen_renderer_test.cc)
target_link_libraries(render_test PRIVATE headclone_render)

headclone_test(cli_test cli/cli_test.cc cli/bad_input_catalogue_test.cc cli/completion_test.cc)
add_dependencies(cli_test headclone)
target_link_libraries(cli_test PRIVATE nlohmann_json::nlohmann_json)

# cmake --install into a temporary prefix, moved, run on its own data; the bash completion.
headclone_test(install_test cli/install_test.cc)
add_dependencies(install_test headclone bash_completion face_detector detection_calibration)
target_link_libraries(install_test PRIVATE headclone_jobs)
target_compile_definitions(install_test PRIVATE CMAKE_COMMAND="${CMAKE_COMMAND}"
                           HEADCLONE_BUILD_DIR="${PROJECT_BINARY_DIR}")

headclone_test(deform_test deform/dirichlet_ffd_test.cc deform/silhouette_fit_test.cc)
target_link_libraries(deform_test PRIVATE headclone_deform)

headclone_test(points_test points/feature_points_3d_test.cc synth/random_subject_test.cc
               synth/turned_mesh_test.cc)
target_link_libraries(points_test PRIVATE headclone_points headclone_synth)

headclone_test(features_test features/structured_snake_test.cc features/photo_features_test.cc)
target_link_libraries(features_test PRIVATE headclone_features)

headclone_test(pipeline_test pipeline/photo_pipeline_test.cc pipeline/calibration_file_test.cc)
target_link_libraries(pipeline_test PRIVATE headclone_pipeline headclone_synth headclone_eval)
add_dependencies(pipeline_test detection_calibration)

headclone_test(texture_test texture/photo_texture_test.cc texture/column_pyramid_test.cc)
target_link_libraries(texture_test PRIVATE headclone_pipeline headclone_texture headclone_synth
                      headclone_eval)

headclone_test(animation_test animation/animation_test.cc animation/blendshapes_test.cc
               animation/eyes_test.cc)
target_link_libraries(animation_test PRIVATE headclone_animation headclone_features headclone_texture
                      headclone_viewer headclone_render
                      headclone_synth)

headclone_test(rangefit_test rangefit/range_fit_test.cc)
target_link_libraries(rangefit_test PRIVATE headclone_rangefit headclone_synth headclone_eval)

headclone_test(jobs_test jobs/scan_batch_test.cc jobs/batch_shard_test.cc jobs/batch_merge_test.cc
               jobs/photo_cameras_test.cc)
target_link_libraries(jobs_test PRIVATE headclone_jobs headclone_synth PkgConfig::OIIO)  # EXIF inputs

headclone_test(editor_test editor/edit_session_test.cc editor/inflation_test.cc
               editor/inflation_edit_test.cc editor/cross_sketch_test.cc
               editor/cross_sketch_edit_test.cc)
add_dependencies(editor_test headclone)
target_link_libraries(editor_test PRIVATE headclone_editor headclone_synth headclone_animation
                      nlohmann_json::nlohmann_json)

headclone_test(web_test web/web_page_test.cc)
add_dependencies(web_test headclone)
target_compile_definitions(web_test PRIVATE
  HEADCLONE_PAGE_CHECK="${CMAKE_CURRENT_SOURCE_DIR}/web/page_check.py")
