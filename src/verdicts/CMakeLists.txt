find_package(Threads REQUIRED)
pipeclimb_library(verdicts SOURCES verdicts.cpp traverse.cpp mirror.cpp sections.cpp DEPS core network robot kinematics mechanics
  PUBLIC_LIBS Threads::Threads)
