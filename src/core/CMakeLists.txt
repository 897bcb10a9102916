# The ground floor: located errors and invariants, typed ids, units, number formatting, strict
# JSON reading with locations, streamed JSON and text output, safe input and output files, limits.
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)
pipeclimb_library(core
  SOURCES errors.cpp files.cpp format.cpp json_doc.cpp json_reader.cpp json_write.cpp table.cpp text.cpp
  PRIVATE_LIBS OpenSSL::Crypto
  PUBLIC_LIBS Threads::Threads Eigen3::Eigen nlohmann_json::nlohmann_json)
