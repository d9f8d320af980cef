# Finds headclone's dependencies. Each failure names the Debian package that provides it.

macro(headclone_require pkg debian)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR
      "headclone: ${pkg} was not found. Install the Debian package '${debian}' "
      "(tools/setup.sh installs every package the project needs).")
  endif()
endmacro()

set(OpenGL_GL_PREFERENCE GLVND)

headclone_require(Eigen3 libeigen3-dev NO_MODULE)
# Debian's OpenImageIO CMake config references command-line tools from another package
# (openimageio-tools), so it is found through pkg-config instead.
find_package(PkgConfig QUIET)
if(NOT PkgConfig_FOUND)
  message(FATAL_ERROR "headclone: pkg-config was not found. Install the Debian package 'pkg-config'.")
endif()
pkg_check_modules(OIIO QUIET IMPORTED_TARGET OpenImageIO)
if(NOT OIIO_FOUND)
  message(FATAL_ERROR "headclone: OpenImageIO was not found. Install the Debian package "
                      "'libopenimageio-dev' (tools/setup.sh installs every package the project needs).")
endif()
headclone_require(Coin libcoin-dev CONFIG)
headclone_require(TinyGLTF libtinygltf-dev)
headclone_require(nlohmann_json nlohmann-json3-dev)
headclone_require(CLI11 libcli11-dev)
headclone_require(spdlog libspdlog-dev)
headclone_require(fmt libfmt-dev)
headclone_require(OpenGL "libgl-dev and libegl-dev" COMPONENTS OpenGL EGL)
headclone_require(CGAL libcgal-dev)
headclone_require(dlib libdlib-dev)
headclone_require(TBB libtbb-dev CONFIG)
headclone_require(Ceres libceres-dev)
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp)
if(NOT NANOFLANN_INCLUDE_DIR)
  message(FATAL_ERROR "headclone: nanoflann was not found. Install the Debian package "
                      "'libnanoflann-dev' (tools/setup.sh installs every package the project needs).")
endif()
headclone_require(glfw3 libglfw3-dev)
pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
if(NOT IMGUI_FOUND OR NOT EXISTS /usr/share/doc/libimgui-dev/examples/backends/imgui_impl_glfw.cpp)
  message(FATAL_ERROR "headclone: Dear ImGui was not found. Install the Debian package "
                      "'libimgui-dev' (tools/setup.sh installs every package the project needs).")
endif()
# OpenCV: only the components used (video files for `headclone animate --video`, the profile
# cascade of the side photo, SSIM in the evaluation; quality is in libopencv-contrib-dev).
headclone_require(OpenCV "libopencv-dev and libopencv-contrib-dev" COMPONENTS core imgproc videoio
                  objdetect quality)
if(HEADCLONE_BUILD_TESTS)
  headclone_require(GTest libgtest-dev)
endif()
