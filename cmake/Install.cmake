# `cmake --install build --prefix P`: the binary in P/bin, its data in P/share/headclone, where
# the installed binary looks first (relative to its own location, core/data_folder.h; so the
# prefix can be moved as a whole), the bash completion in P/share/bash-completion/completions and
# the docs in P/share/doc/headclone. docs/cli.md ("Installing") gives the lookup order.
set(data share/headclone)
install(TARGETS headclone RUNTIME DESTINATION bin)
install(DIRECTORY generic_models/ DESTINATION ${data}/generic_models)
install(FILES ${HEADCLONE_FACE_DETECTOR_FILE} ${HEADCLONE_CALIBRATION_FILE}
        DESTINATION ${data}/models)
install(DIRECTORY examples/ DESTINATION ${data}/examples)
# The web viewer (jobs/web_page.cc's kWebPageFiles, in the layout of web/): the page's sources
# and the three.js files it imports, from the npm package tools/build.sh installs (skipped when it
# is not there: `headclone web` then says that three.js is missing).
install(DIRECTORY web/page/ DESTINATION ${data}/web/page)
set(three web/node_modules/three)
install(FILES ${three}/LICENSE DESTINATION ${data}/${three} OPTIONAL)
install(FILES ${three}/build/three.module.js ${three}/build/three.core.js
        DESTINATION ${data}/${three}/build OPTIONAL)
install(FILES ${three}/examples/jsm/loaders/GLTFLoader.js
        DESTINATION ${data}/${three}/examples/jsm/loaders OPTIONAL)
install(FILES ${three}/examples/jsm/controls/OrbitControls.js
        DESTINATION ${data}/${three}/examples/jsm/controls OPTIONAL)
install(FILES ${three}/examples/jsm/utils/BufferGeometryUtils.js
              ${three}/examples/jsm/utils/SkeletonUtils.js
        DESTINATION ${data}/${three}/examples/jsm/utils OPTIONAL)
install(FILES ${PROJECT_BINARY_DIR}/completions/headclone
        DESTINATION share/bash-completion/completions)
install(FILES README.md DESTINATION share/doc/headclone)
install(DIRECTORY docs/ DESTINATION share/doc/headclone/docs)
