# Programs that build the project's own models. The generic head is generated deterministically
# and its files are committed in generic_models/; `cmake --build build --target generic_models`
# regenerates them. One file per step (generic_head/main.cc describes them): the base surface and
# its relief, the skin grid with its openings, the eyeballs and teeth, the textures, the assembled
# mesh, the feature points, the wireframes and the animation structure (MPAs, FAP mappings).
add_executable(make_generic_head
  generic_head/relief.cc
  generic_head/surface.cc
  generic_head/skin.cc
  generic_head/parts.cc
  generic_head/textures.cc
  generic_head/assembly.cc
  generic_head/lookup.cc
  generic_head/feature_points.cc
  generic_head/wireframes.cc
  generic_head/mpas.cc
  generic_head/fap_mappings.cc
  generic_head/main.cc)
target_link_libraries(make_generic_head PRIVATE headclone_core)
add_custom_target(generic_models
  COMMAND make_generic_head ${PROJECT_SOURCE_DIR}/generic_models
  DEPENDS make_generic_head
  COMMENT "Regenerating generic_models/ (commit the result)")

add_executable(render_generic_head_docs render_generic_head_docs.cc)
target_link_libraries(render_generic_head_docs PRIVATE headclone_core headclone_render)
add_custom_target(generic_head_docs
  COMMAND render_generic_head_docs ${PROJECT_SOURCE_DIR}/generic_models ${PROJECT_SOURCE_DIR}/docs/images
  DEPENDS render_generic_head_docs
  COMMENT "Rendering docs/images/generic_head_*.png")

# dlib's face detector in its plain serialization, for PhotoNormalizer (NormalizeOptions::
# face_detector): built from the dlib the project links, never committed.
add_executable(make_face_detector make_face_detector.cc)
target_link_libraries(make_face_detector PRIVATE headclone_core dlib::dlib)
add_custom_command(OUTPUT ${HEADCLONE_FACE_DETECTOR_FILE}
  COMMAND make_face_detector ${HEADCLONE_FACE_DETECTOR_FILE}
  DEPENDS make_face_detector
  COMMENT "Writing dlib's face detector to ${HEADCLONE_FACE_DETECTOR_FILE}")
add_custom_target(face_detector ALL DEPENDS ${HEADCLONE_FACE_DETECTOR_FILE})
add_dependencies(headclone_normalize face_detector)

# The calibration on the generic head's own photos (pipeline/calibration_file.h) for the photo
# path's and the scan path's default options, which every process would otherwise measure again
# (a few seconds): written after the generic head and the face detector, and again whenever the
# code that measures it changes (make_calibration links it). Never committed: it depends on the
# renderer of the machine that builds.
add_executable(make_calibration make_calibration.cc)
target_link_libraries(make_calibration PRIVATE headclone_rangefit)
file(GLOB generic_model_files CONFIGURE_DEPENDS ${HEADCLONE_GENERIC_MODELS_DIR}/*)
add_custom_command(OUTPUT ${HEADCLONE_CALIBRATION_FILE}
  COMMAND make_calibration ${HEADCLONE_GENERIC_MODELS_DIR} ${HEADCLONE_CALIBRATION_FILE}
  DEPENDS make_calibration ${HEADCLONE_FACE_DETECTOR_FILE} ${generic_model_files}
  COMMENT "Writing the calibration on the generic head's photos to ${HEADCLONE_CALIBRATION_FILE}")
add_custom_target(detection_calibration ALL DEPENDS ${HEADCLONE_CALIBRATION_FILE})
add_dependencies(headclone detection_calibration)
