add_library(pc_robot STATIC robot.cpp)
target_include_directories(pc_robot PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pc_robot PUBLIC pc_network nlohmann_json::nlohmann_json)
