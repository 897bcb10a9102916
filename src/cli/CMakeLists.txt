# Two programs from one main.cpp: pipeclimb (every command; `render` and `report` forwarded) and
# pipeclimb-pictures (everything, with the drawing layers), so that the commands that do not draw
# start without loading OpenCV and OSMesa (docs/design.md).
pipeclimb_library(cli
  SOURCES common.cpp options.cpp info.cpp export.cpp paths.cpp robot_cmd.cpp check.cpp envelope.cpp
          simulate.cpp import_cmd.cpp survey_cmd.cpp design_cmd.cpp pictures.cpp
  DEPS core network pcf geometry robot kinematics mechanics dynamics multibody verdicts records study survey
       design
       scene3d
  PUBLIC_LIBS CLI11::CLI11)
target_compile_definitions(pc_cli PRIVATE PIPECLIMB_VERSION="${PROJECT_VERSION}")
add_executable(pipeclimb main.cpp)
target_compile_definitions(pipeclimb PRIVATE PIPECLIMB_VERSION="${PROJECT_VERSION}")
target_link_libraries(pipeclimb PRIVATE pc_cli)
add_executable(pipeclimb-pictures main.cpp render_cmd.cpp report_cmd.cpp)
target_compile_definitions(pipeclimb-pictures PRIVATE PIPECLIMB_VERSION="${PROJECT_VERSION}"
                                                      PIPECLIMB_PICTURES=1)
target_link_libraries(pipeclimb-pictures PRIVATE pc_cli pc_render pc_report)
# pipeclimb runs pipeclimb-pictures for render and report: build both whenever either is asked.
add_dependencies(pipeclimb pipeclimb-pictures)
# The command-line layer is glue: option parsing (CLI11, header-only, most of each file's compile
# time) and calls into the layers below. It is compiled for compile speed, not run speed: -O1 in
# the release build (measured: cli/check.cpp 9.5 -> 6.7 s), -O0 under the sanitizers (16 -> ~9 s).
foreach(t pc_cli pipeclimb pipeclimb-pictures)
  if(PIPECLIMB_SANITIZE)
    target_compile_options(${t} PRIVATE -O0)
  else()
    target_compile_options(${t} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
endforeach()
