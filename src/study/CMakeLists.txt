# The study: one network, robot and options, and every result computed from them at most once.
pipeclimb_library(study SOURCES study.cpp
  DEPS core network pcf geometry robot kinematics mechanics dynamics multibody verdicts records)
