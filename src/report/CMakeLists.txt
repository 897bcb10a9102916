set(_t ${PROJECT_SOURCE_DIR}/templates)
# The 3-D view: web/src/view3d.js with three.js (npm, web/package-lock.json) bundled by esbuild
# into one classic script at configure time (it takes well under a second), compiled in with
# three.js's licence; the report writes both beside its pages.
set(_web ${PROJECT_SOURCE_DIR}/web)
set(_bundle ${CMAKE_CURRENT_BINARY_DIR}/view3d.js)
if(NOT EXISTS ${_web}/node_modules/.bin/esbuild OR NOT EXISTS ${_web}/node_modules/three/LICENSE)
  message(FATAL_ERROR "web/node_modules is missing (three.js and esbuild for the report's 3-D "
                      "view): run scripts/setup.sh, or `npm ci` in web/")
endif()
execute_process(
  COMMAND ${_web}/node_modules/.bin/esbuild ${_web}/src/view3d.js --bundle --format=iife --minify
          --target=es2019 --legal-comments=none --log-level=warning --outfile=${_bundle}
  RESULT_VARIABLE _esbuild_rc)
if(NOT _esbuild_rc EQUAL 0)
  message(FATAL_ERROR "esbuild could not bundle web/src/view3d.js (exit ${_esbuild_rc})")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_web}/src/view3d.js
                                                                ${_web}/package-lock.json)
configure_file(${_web}/node_modules/three/LICENSE ${CMAKE_CURRENT_BINARY_DIR}/three_license.txt
               COPYONLY)
embed_text_files(${CMAKE_CURRENT_BINARY_DIR}/embedded_templates.cpp
  NAMESPACE pipeclimb::report::embedded
  FILES ${_t}/index.mustache ${_t}/network.mustache ${_t}/cover.mustache ${_t}/design.mustache ${_t}/style.css ${_bundle}
        ${CMAKE_CURRENT_BINARY_DIR}/three_license.txt)
find_package(OpenSSL REQUIRED)
pipeclimb_library(report SOURCES report.cpp page.cpp paper.cpp pdf.cpp design_page.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_templates.cpp
  DEPS core network geometry robot kinematics mechanics dynamics multibody verdicts records study
       survey design scene3d render
  PRIVATE_LIBS OpenSSL::Crypto)
