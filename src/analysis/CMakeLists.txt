add_library(pc_analysis STATIC wall.cpp suspension.cpp envelope.cpp)
target_include_directories(pc_analysis PUBLIC ${PROJECT_SOURCE_DIR}/src)
find_package(Threads REQUIRED)
target_link_libraries(pc_analysis PUBLIC pc_geometry pc_kinematics pc_robot pc_network Threads::Threads)
