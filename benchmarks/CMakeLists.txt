find_package(benchmark REQUIRED)

add_executable(continuum-bench bench_kinematics.cpp)
target_link_libraries(continuum-bench PRIVATE continuum continuum_warnings benchmark::benchmark)

add_executable(continuum-bench-workspace bench_workspace.cpp)
target_link_libraries(continuum-bench-workspace PRIVATE continuum continuum_warnings
  benchmark::benchmark)
