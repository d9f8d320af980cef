# libFuzzer harnesses, one per reader of untrusted bytes (docs/hardening.md). Configured only with
# -DHEADCLONE_BUILD_FUZZERS=ON and clang; the top-level CMakeLists.txt then compiles every target
# of the build dir with ASan + UBSan + coverage. `cmake --build build-fuzz --target fuzzers`
# builds the harnesses and the libraries they link, nothing else; tools/run_fuzzers.sh runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "headclone: HEADCLONE_BUILD_FUZZERS needs clang (libFuzzer); configure with "
                      "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
endif()

add_custom_target(fuzzers)
function(headclone_fuzzer name)
  add_executable(fuzz_${name} ${name}_fuzzer.cc)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers fuzz_${name})
endfunction()

headclone_fuzzer(vrml headclone_core spdlog::spdlog)
headclone_fuzzer(obj headclone_core)
headclone_fuzzer(ply headclone_core)
headclone_fuzzer(glb headclone_core)
headclone_fuzzer(image headclone_core)
headclone_fuzzer(fap headclone_animation)
headclone_fuzzer(script headclone_animation)
headclone_fuzzer(features headclone_features)
