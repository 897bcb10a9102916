# Records: the versioned schemas of every result and their JSON, CSV and text writers.
pipeclimb_library(records SOURCES info.cpp paths.cpp envelope.cpp check.cpp simulate.cpp robot.cpp import.cpp
  DEPS core network pcf robot kinematics mechanics dynamics verdicts)
