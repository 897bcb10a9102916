# The ground floor: errors, limits, text, safe input and output. Every other layer sits on it.
find_package(Threads REQUIRED)
add_library(pc_core STATIC errors.cpp files.cpp text.cpp)
target_include_directories(pc_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pc_core PUBLIC Threads::Threads nlohmann_json::nlohmann_json)
