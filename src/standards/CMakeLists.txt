set(_data ${PROJECT_SOURCE_DIR}/data/standards)
embed_text_files(${CMAKE_CURRENT_BINARY_DIR}/embedded_tables.cpp
  NAMESPACE pipeclimb::standards::embedded
  FILES ${_data}/b36_10m.csv ${_data}/b16_9.csv ${_data}/SOURCES.md)
pipeclimb_library(standards SOURCES standards.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_tables.cpp DEPS core)
