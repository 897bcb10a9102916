find_package(Threads REQUIRED)
pipeclimb_library(verdicts SOURCES verdicts.cpp traverse.cpp DEPS core network robot kinematics mechanics
  PUBLIC_LIBS Threads::Threads)
