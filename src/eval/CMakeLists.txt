# eval: measuring a head against a known answer, for the tests, the benchmarks and
# `headclone demo`; production stages never link it. shape_error: a clone against its subject;
# image_fidelity: PSNR and SSIM over a mask (OpenCV's quality module, from libopencv-contrib-dev,
# stays inside image_fidelity.cc); texture_fidelity: a clone's re-render against its photos over
# the face; head_accuracy: a head against a real scan (similarity ICP).
add_library(headclone_eval shape_error.cc image_fidelity.cc texture_fidelity.cc head_accuracy.cc)
target_link_libraries(headclone_eval PUBLIC headclone_core headclone_points headclone_pipeline
                      nlohmann_json::nlohmann_json
                      PRIVATE headclone_rangefit opencv_core opencv_imgproc opencv_quality)
