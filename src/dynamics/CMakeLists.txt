add_library(pc_dynamics STATIC drive.cpp simulate.cpp)
target_include_directories(pc_dynamics PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pc_dynamics PUBLIC pc_analysis pc_kinematics pc_robot pc_network)
