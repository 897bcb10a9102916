add_executable(pipeclimb_bench bench_route.cpp)
target_link_libraries(pipeclimb_bench PRIVATE pc_dynamics pc_analysis pc_kinematics pc_geometry pc_network benchmark::benchmark)
target_compile_definitions(pipeclimb_bench PRIVATE PIPECLIMB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
