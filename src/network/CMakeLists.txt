add_library(pc_network STATIC json_doc.cpp network.cpp pcf.cpp route.cpp)
target_include_directories(pc_network PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(pc_network PUBLIC pc_core pc_standards Eigen3::Eigen nlohmann_json::nlohmann_json)
