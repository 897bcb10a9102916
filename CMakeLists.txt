cmake_minimum_required(VERSION 3.22)
project(pipeclimb VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PIPECLIMB_BUILD_TESTS "Build the Catch2 tests" ON)
option(PIPECLIMB_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CGAL REQUIRED)

include(cmake/EmbedFiles.cmake)

add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-restrict)

# Layers, bottom up (STYLE.md): each links only the layers below it.
add_subdirectory(src/standards)
add_subdirectory(src/network)
add_subdirectory(src/geometry)
add_subdirectory(src/robot)
add_subdirectory(src/kinematics)
add_subdirectory(src/analysis)
add_subdirectory(src/dynamics)
add_subdirectory(src/render)
add_subdirectory(src/cli)

if(PIPECLIMB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PIPECLIMB_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
