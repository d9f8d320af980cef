# Benchmarks: JSON on stdout, run by hand (not part of the test suite).

# What every benchmark's main shares (header-only bench_common.h: command line, default data
# folder, timed runs and medians, errors, JSON output).
add_library(headclone_bench_common INTERFACE)
target_include_directories(headclone_bench_common INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(headclone_bench_common INTERFACE
                           HEADCLONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(headclone_bench_common INTERFACE nlohmann_json::nlohmann_json)

#   build/bench/io_render_bench --repeat 5
add_executable(io_render_bench io_render_bench.cc)
target_link_libraries(io_render_bench PRIVATE headclone_core headclone_render
                      headclone_bench_common)

#   build/bench/dffd_bench --repeat 5
add_executable(dffd_bench dffd_bench.cc)
target_link_libraries(dffd_bench PRIVATE headclone_deform headclone_bench_common)

#   build/bench/photo_bench [--data ../shared/data] [--pair DIR]  (accuracy and speed on the LPS renders, or on a photo pair of the scan)
add_executable(photo_bench photo_bench.cc)
target_link_libraries(photo_bench PRIVATE headclone_pipeline headclone_jobs headclone_eval headclone_bench_common)

#   build/bench/scan_bench [--data ../shared/data] [--repeat 5]   (range scans: accuracy, speed)
add_executable(scan_bench scan_bench.cc)
target_link_libraries(scan_bench PRIVATE headclone_rangefit headclone_eval headclone_bench_common)

#   build/bench/animation_bench [--data ../shared/data] [--repeat 20]   (per-frame playback cost)
add_executable(animation_bench animation_bench.cc)
target_link_libraries(animation_bench PRIVATE headclone_animation headclone_render
                      headclone_bench_common)

#   build/bench/editor_bench [--data ../shared/data] [--repeat 5]   (the editor's update latency)
add_executable(editor_bench editor_bench.cc)
target_link_libraries(editor_bench PRIVATE headclone_editor headclone_bench_common)

#   build/bench/batch_bench [--data ../shared/data] [--copies 8] [--jobs 1,2] [--repeat 1]
#   (the scan batch's throughput on copies of the LPS scans; --binary PATH runs another build)
add_executable(batch_bench batch_bench.cc)
target_link_libraries(batch_bench PRIVATE headclone_jobs headclone_bench_common)

#   build/bench/photo_matrix_bench [--subjects 3] [--size 1024] [--only TEXT]
#   (the photo path on synthetic subjects: perspective, side yaw, pitch, roll, rooms)
add_executable(photo_matrix_bench photo_matrix_bench.cc)
target_link_libraries(photo_matrix_bench PRIVATE headclone_pipeline headclone_synth headclone_eval
                      headclone_bench_common)
