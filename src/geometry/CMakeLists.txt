# The only library that links CGAL (STYLE.md).
add_library(pc_geometry STATIC bore.cpp)
target_include_directories(pc_geometry PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pc_geometry PUBLIC pc_network PRIVATE CGAL::CGAL)
