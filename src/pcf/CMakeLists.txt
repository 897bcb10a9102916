pipeclimb_library(pcf SOURCES text.cpp records.cpp bores.cpp graph.cpp emit.cpp import.cpp
  DEPS core standards network)
