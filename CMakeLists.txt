cmake_minimum_required(VERSION 3.25)
project(headclone VERSION 0.1.0 LANGUAGES CXX C)

# Release by default: the pipeline is numeric and the tests build real heads.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra)

option(HEADCLONE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HEADCLONE_BUILD_FUZZERS
       "Build the libFuzzer harnesses in fuzz/ (clang only; every target of the build dir gets ASan+UBSan)"
       OFF)
if(HEADCLONE_BUILD_FUZZERS)
  # Set before src/ so that the libraries the harnesses link are instrumented too. Only a build
  # dir configured with the option is affected (tools/run_fuzzers.sh uses build-fuzz/).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g -O1)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency comes from a Debian package. A missing one stops the configure step with the
# package to install (tools/setup.sh installs them all).
include(cmake/Dependencies.cmake)

set(HEADCLONE_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(HEADCLONE_GENERIC_MODELS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/generic_models)
# Written by the build (tools/make_face_detector), read by the normalizer.
set(HEADCLONE_FACE_DETECTOR_FILE ${CMAKE_BINARY_DIR}/models/frontal_face_detector.dat)
# Written by the build (tools/make_calibration), read by the photo pipeline.
set(HEADCLONE_CALIBRATION_FILE ${CMAKE_BINARY_DIR}/models/detection_calibration.json)

add_subdirectory(src)
add_subdirectory(tools)
include(cmake/Install.cmake)

if(HEADCLONE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
if(HEADCLONE_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
