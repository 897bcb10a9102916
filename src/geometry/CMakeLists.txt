# The only library that links CGAL (docs/design.md).
pipeclimb_library(geometry SOURCES bore.cpp DEPS core network PRIVATE_LIBS CGAL::CGAL)
