add_executable(pipeclimb_bench bench_route.cpp)
target_link_libraries(pipeclimb_bench PRIVATE pc_study pc_records pc_verdicts pc_dynamics pc_mechanics pc_pcf pc_kinematics pc_geometry pc_network benchmark::benchmark)
target_compile_definitions(pipeclimb_bench PRIVATE PIPECLIMB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Ray-casting comparison against Intel Embree 3 (libembree-dev): a benchmark only.
find_package(embree 3 QUIET)
if(embree_FOUND)
  add_executable(pipeclimb_bench_rays bench_rays.cpp)
  target_link_libraries(pipeclimb_bench_rays PRIVATE pc_mechanics pc_pcf pc_geometry pc_network embree benchmark::benchmark)
  target_compile_definitions(pipeclimb_bench_rays PRIVATE PIPECLIMB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
