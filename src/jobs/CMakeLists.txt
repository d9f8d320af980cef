# jobs: the controllers between the CLI and the stages, as library code with Options + Check()
# and a Summary: a head's output files (head_outputs), a photo pair's cameras (photo_cameras), one scan to a head folder (scan_job), many
# scans in parallel, resumable and shardable (scan_batch), a scheduler's array task's shard and the
# shards' locks (batch_shard), the shards' reports merged (batch_merge), a head's web page
# (web_page: the page's sources and three.js come from web/). The CLI, the benchmarks
# and the tests call them.
add_library(headclone_jobs head_outputs.cc photo_cameras.cc scan_job.cc scan_batch.cc batch_shard.cc batch_merge.cc
                           web_page.cc)
target_link_libraries(headclone_jobs PUBLIC headclone_pipeline headclone_rangefit
                      nlohmann_json::nlohmann_json
                      PRIVATE headclone_animation headclone_render fmt::fmt spdlog::spdlog TBB::tbb)
target_compile_definitions(headclone_jobs PRIVATE
  HEADCLONE_WEB_VIEWER_DIR="${PROJECT_SOURCE_DIR}/web")
