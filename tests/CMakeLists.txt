find_package(Catch2 2 REQUIRED)
add_executable(pipeclimb_tests
  main.cpp
  standards/standards_test.cpp
  network/network_test.cpp
  network/route_test.cpp
  network/pcf_test.cpp
  geometry/bore_test.cpp
  robot/robot_test.cpp
  kinematics/paths_test.cpp
  analysis/suspension_test.cpp
  analysis/check_test.cpp
  dynamics/dynamics_test.cpp
  render/render_test.cpp)
target_link_libraries(pipeclimb_tests PRIVATE pc_render pc_dynamics pc_analysis pc_kinematics pc_robot pc_geometry pc_network pc_standards Catch2::Catch2)
target_include_directories(pipeclimb_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pipeclimb_tests PRIVATE
  PIPECLIMB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
include(Catch)
catch_discover_tests(pipeclimb_tests)
add_subdirectory(cli)
add_subdirectory(report)
