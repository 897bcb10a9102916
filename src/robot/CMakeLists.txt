pipeclimb_library(robot SOURCES robot.cpp DEPS core)
