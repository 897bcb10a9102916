# The only library that links OpenCV and OSMesa (STYLE.md). OSMesa alone provides the GL entry
# points; linking libGL ahead of it gives black frames.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio freetype)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
add_library(pc_render STATIC chart.cpp frames.cpp)
target_include_directories(pc_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(pc_render PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pc_render PUBLIC pc_dynamics pc_analysis pc_geometry pc_kinematics pc_robot pc_network
                      PRIVATE ${OpenCV_LIBS} ${OSMESA_LIBRARY})
