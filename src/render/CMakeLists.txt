# The only library that links OpenCV and OSMesa (docs/design.md). OSMesa alone provides the GL
# entry points; linking libGL ahead of it gives black frames. The drawing takes a Scene of
# results; scene.cpp asks a study for them.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio freetype)
find_library(OSMESA_LIBRARY OSMesa REQUIRED)
pipeclimb_library(render SOURCES chart.cpp design_charts.cpp frames.cpp network_charts.cpp scene.cpp
  DEPS core network geometry robot kinematics mechanics dynamics verdicts study survey design
  PRIVATE_LIBS ${OpenCV_LIBS} ${OSMESA_LIBRARY})
target_include_directories(pc_render PRIVATE ${OpenCV_INCLUDE_DIRS})
