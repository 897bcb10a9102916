# libFuzzer harnesses (clang only): configure with -DPIPECLIMB_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++.
# scripts/fuzz.sh builds and runs them.
foreach(name network_json robot_json pcf)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE pc_robot pc_pcf pc_network pc_standards pc_core)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
