pipeclimb_library(cli
  SOURCES common.cpp options.cpp info.cpp export.cpp paths.cpp robot_cmd.cpp check.cpp envelope.cpp
          simulate.cpp render_cmd.cpp report_cmd.cpp import_cmd.cpp
  DEPS core network pcf geometry robot kinematics mechanics dynamics verdicts records study render report
  PUBLIC_LIBS CLI11::CLI11)
add_executable(pipeclimb main.cpp)
target_compile_definitions(pipeclimb PRIVATE PIPECLIMB_VERSION="${PROJECT_VERSION}")
target_compile_definitions(pc_cli PRIVATE PIPECLIMB_VERSION="${PROJECT_VERSION}")
target_link_libraries(pipeclimb PRIVATE pc_cli)
