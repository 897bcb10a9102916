pipeclimb_library(mechanics SOURCES wall.cpp suspension.cpp poses.cpp
  DEPS core network geometry robot kinematics)
