# core: mesh, image and feature-point data plus all file I/O. Third-party readers stay private:
# OpenImageIO only in image_io.cc, Coin3D only in vrml_read.cc, tinygltf only in gltf_read.cc and
# gltf_write.cc. VRML/Inventor text is checked before Coin parses it (vrml_prescan.cc, behind the
# internal vrml_prescan.h) and written by hand (vrml_write.cc). data_folder.cc finds the data of
# an installed binary (share/headclone beside its bin/) before the compiled-in source tree paths;
# json_file.cc reads a JSON file with the file named in its errors.
add_library(headclone_core
  atomic_file.cc
  data_folder.cc
  image_io.cc
  memory.cc
  mesh.cc
  mesh_io.cc
  obj_io.cc
  ply_io.cc
  gltf_read.cc
  gltf_read_checks.cc
  gltf_write.cc
  vrml_prescan.cc
  vrml_read.cc
  vrml_write.cc
  generic_head.cc
  json_file.cc
  mesh_checks.cc
  pyramid.cc
)
target_include_directories(headclone_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(headclone_core
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::OIIO Coin::Coin TinyGLTF::TinyGLTF spdlog::spdlog fmt::fmt TBB::tbb
          nlohmann_json::nlohmann_json)
target_compile_definitions(headclone_core PRIVATE
  HEADCLONE_GENERIC_MODELS_DIR="${PROJECT_SOURCE_DIR}/generic_models")
