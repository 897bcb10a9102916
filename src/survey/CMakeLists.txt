# The survey of a plant line: every route of a PCF network, both ways, and its coverage.
pipeclimb_library(survey SOURCES survey.cpp records.cpp
  DEPS core network pcf geometry robot kinematics mechanics dynamics multibody verdicts records study)
