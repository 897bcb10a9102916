find_package(Catch2 2 REQUIRED)
# Catch2's main, compiled once for both test executables (it is the slowest file to compile).
add_library(pc_catch_main OBJECT main.cpp)
target_link_libraries(pc_catch_main PRIVATE Catch2::Catch2)
# It is Catch2's runner, not our code: unoptimised and uninstrumented it compiles in a fifth of the
# time (measured under ASan: 98 s -> 19 s), and the tests' own files keep their flags.
set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS "-O0;-g0")
if(PIPECLIMB_SANITIZE)
  set_property(SOURCE main.cpp APPEND PROPERTY COMPILE_OPTIONS "-fno-sanitize=all")
endif()
add_executable(pipeclimb_tests
  $<TARGET_OBJECTS:pc_catch_main>
  core/json_write_test.cpp
  standards/standards_test.cpp
  network/network_test.cpp
  network/route_test.cpp
  network/pcf_test.cpp
  geometry/bore_test.cpp
  robot/robot_test.cpp
  kinematics/paths_test.cpp
  mechanics/suspension_test.cpp
  verdicts/check_test.cpp
  dynamics/dynamics_test.cpp
  survey/survey_test.cpp
  design/design_test.cpp
  scene3d/scene3d_test.cpp
  render/render_test.cpp)
target_link_libraries(pipeclimb_tests PRIVATE pc_report pc_render pc_scene3d TinyGLTF::TinyGLTF pc_design pc_survey pc_study pc_records pc_verdicts pc_dynamics pc_mechanics pc_pcf pc_kinematics pc_robot pc_geometry pc_network pc_standards pc_core Catch2::Catch2)
target_include_directories(pipeclimb_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pipeclimb_tests PRIVATE
  PIPECLIMB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Under the sanitizers the tests' own files (assertions around calls into the libraries, which
# keep their flags) are compiled unoptimised: they compile in about half the time.
if(PIPECLIMB_SANITIZE)
  target_compile_options(pipeclimb_tests PRIVATE -O0)
endif()
include(Catch)
catch_discover_tests(pipeclimb_tests)
add_subdirectory(cli)
add_subdirectory(report)
# Every GLB the tool writes passes the Khronos glTF validator (npm, web/node_modules).
add_test(NAME glb_validator COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scene3d/glb_validator.sh
  $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
# The report in a real browser: the 3-D view renders and responds, pages fit a phone (heavy: a
# report and a browser; not under the sanitizers, whose instrumented report adds nothing here).
if(NOT PIPECLIMB_SANITIZE)
  add_test(NAME report_browser COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_browser_test.sh
    $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
  set_tests_properties(report_browser PROPERTIES LABELS heavy COST 60)
endif()
# Design sweeps in pieces: shards (--shard, Slurm's array variables, GNU parallel) merged equal
# the run in one piece; a killed shard resumes; every error's message and exit code.
add_test(NAME design_shards COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/design/design_shards_test.sh
  $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
# Heavy: under the sanitizers its ~40 design runs take ~9 minutes; the shard files' code is
# covered there by design_test.cpp's in-process case.
set_tests_properties(design_shards PROPERTIES LABELS heavy COST 40)
# On a real Slurm: a single-node cluster started for the test (slurm-wlm, munge), the array job
# and its merge submitted by scripts/slurm/submit-design.sh; skipped (77, saying why) where the
# daemons cannot run. Not under the sanitizers (the same program as design_shards, in jobs).
if(NOT PIPECLIMB_SANITIZE)
  add_test(NAME design_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/design/slurm_test.sh
    $<TARGET_FILE:pipeclimb> ${PROJECT_SOURCE_DIR})
  set_tests_properties(design_slurm PROPERTIES LABELS heavy SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
add_test(NAME layer_order COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.py ${PROJECT_SOURCE_DIR})
# The multibody engine's tests: a paper traverse each, so label "heavy": not run under the
# sanitizers, so not built there either.
if(NOT PIPECLIMB_SANITIZE)
add_executable(pipeclimb_multibody_tests $<TARGET_OBJECTS:pc_catch_main>
  multibody/multibody_test.cpp)
target_link_libraries(pipeclimb_multibody_tests PRIVATE pc_multibody pc_dynamics pc_mechanics
  pc_pcf pc_kinematics pc_robot pc_geometry pc_network pc_standards pc_core Catch2::Catch2)
target_include_directories(pipeclimb_multibody_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pipeclimb_multibody_tests PRIVATE
  PIPECLIMB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(pipeclimb_multibody_tests PROPERTIES LABELS heavy COST 80)
endif()
