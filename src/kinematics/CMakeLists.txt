add_library(pc_kinematics STATIC paths.cpp)
target_include_directories(pc_kinematics PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pc_kinematics PUBLIC pc_network pc_robot)
