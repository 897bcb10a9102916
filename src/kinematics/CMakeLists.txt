pipeclimb_library(kinematics SOURCES paths.cpp DEPS core network robot)
