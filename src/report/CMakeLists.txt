set(_t ${PROJECT_SOURCE_DIR}/templates)
embed_text_files(${CMAKE_CURRENT_BINARY_DIR}/embedded_templates.cpp
  NAMESPACE pipeclimb::report::embedded
  FILES ${_t}/index.mustache ${_t}/network.mustache ${_t}/style.css)
pipeclimb_library(report SOURCES report.cpp page.cpp paper.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_templates.cpp
  DEPS core network geometry robot kinematics mechanics dynamics multibody verdicts records study
       survey render)
