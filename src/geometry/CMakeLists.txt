# The only library that links CGAL (docs/design.md).
pipeclimb_library(geometry SOURCES bore.cpp DEPS core network PRIVATE_LIBS CGAL::CGAL)
# Under the sanitizers the CGAL translation unit is the build's longest by far (-O2: 310 s, the
# critical path of the instrumented build; -O1: 180 s): it gets -O1 there, the rest keeps -O2.
if(PIPECLIMB_SANITIZE)
  set_source_files_properties(bore.cpp PROPERTIES COMPILE_OPTIONS "-O1")
endif()
