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
option(PIPECLIMB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PIPECLIMB_FUZZ "Build only the input readers and their libFuzzer harnesses (clang)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)

include(cmake/EmbedFiles.cmake)
include(cmake/Layers.cmake)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
if(PIPECLIMB_SANITIZE OR PIPECLIMB_FUZZ)
  # UB stops the run (no recovery), so a test or a fuzz input that hits it fails.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PIPECLIMB_SANITIZE)
  # Executables not position-independent: an instrumented PIE carries ~1.7 million relative
  # relocations (ASan's global descriptors) that the loader applies at every start. Measured:
  # `pipeclimb --version` under ASan 0.37 s as PIE, 0.16 s with -no-pie; the CLI suites start
  # several hundred processes.
  add_link_options(-no-pie)
endif()

if(PIPECLIMB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PIPECLIMB_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_subdirectory(src/core)
  add_subdirectory(src/standards)
  add_subdirectory(src/network)
  add_subdirectory(src/pcf)
  add_subdirectory(src/robot)
  add_subdirectory(fuzz)
  return()
endif()

find_package(CLI11 REQUIRED)
find_package(CGAL REQUIRED)
find_package(TinyGLTF REQUIRED)

# Layers, bottom up (cmake/Layers.cmake, docs/design.md): each links only the layers below it.
foreach(layer IN LISTS PIPECLIMB_LAYERS)
  add_subdirectory(src/${layer})
endforeach()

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
