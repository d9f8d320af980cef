# normalize: face, landmarks and silhouettes on the two photos, and their wireframe frames
# (paper 2.1); the steps are listed in normalize_steps.h. dlib and the OpenCV profile cascade stay
# inside photo_normalize.cc, Ceres inside pose_fits.cc.
add_library(headclone_normalize photo_normalize.cc silhouette.cc person_mask.cc photo_rotation.cc pose_fits.cc
            profile_marks.cc view_frames.cc)
target_link_libraries(headclone_normalize PUBLIC headclone_core PRIVATE dlib::dlib Ceres::ceres
                      opencv_core opencv_imgproc opencv_objdetect)
target_compile_definitions(headclone_normalize PRIVATE
  HEADCLONE_FACE_DETECTOR_FILE="${HEADCLONE_FACE_DETECTOR_FILE}")
