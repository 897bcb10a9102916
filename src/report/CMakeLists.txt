set(_t ${PROJECT_SOURCE_DIR}/templates)
embed_text_files(${CMAKE_CURRENT_BINARY_DIR}/embedded_templates.cpp
  NAMESPACE pipeclimb::report::embedded
  FILES ${_t}/index.mustache ${_t}/network.mustache ${_t}/style.css)
add_library(pc_report STATIC report.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_templates.cpp)
target_include_directories(pc_report PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pc_report PUBLIC pc_render pc_dynamics pc_analysis pc_kinematics pc_geometry pc_robot pc_network)
