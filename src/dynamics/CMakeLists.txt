pipeclimb_library(dynamics SOURCES drive.cpp simulate.cpp DEPS core network robot kinematics mechanics)
