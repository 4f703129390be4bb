# libFuzzer harnesses for every reader of outside data (scripts/fuzz.sh builds and runs them).
# Needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ -DCONTINUUM_BUILD_FUZZERS=ON and
# -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined" so the library is instrumented.
foreach(name waypoints_csv obstacles_csv trajectory_csv arm_json lookup_table reachability_map)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE continuum continuum_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_make_seeds ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE continuum continuum_warnings)
