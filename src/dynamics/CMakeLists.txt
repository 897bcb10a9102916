pipeclimb_library(dynamics SOURCES bends.cpp drive.cpp simulate.cpp DEPS core network robot kinematics mechanics)
