# The only library that links CGAL (docs/design.md).
pipeclimb_library(geometry SOURCES bore.cpp DEPS core network PRIVATE_LIBS CGAL::CGAL)
if(PIPECLIMB_SANITIZE)
  # The CGAL unit keeps UndefinedBehaviorSanitizer but not AddressSanitizer's instrumentation:
  # instrumenting CGAL's templates doubles the unit's compile (measured 112 s -> 220 s, the
  # longest unit of the sanitizer build). Its heap is still ASan's (malloc is intercepted), so
  # the instrumented layers' reads and writes of what it returns are checked.
  set_source_files_properties(bore.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=address")
endif()
