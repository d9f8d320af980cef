# normalize: face, landmarks and silhouettes on the two photos, and their wireframe frames
# (paper 2.1). dlib stays inside photo_normalize.cc.
add_library(headclone_normalize photo_normalize.cc)
target_link_libraries(headclone_normalize PUBLIC headclone_core PRIVATE dlib::dlib Ceres::ceres
                      opencv_core opencv_imgproc opencv_objdetect)
target_compile_definitions(headclone_normalize PRIVATE
  HEADCLONE_FACE_DETECTOR_FILE="${HEADCLONE_FACE_DETECTOR_FILE}")
