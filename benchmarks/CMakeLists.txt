find_package(benchmark REQUIRED)

add_executable(continuum-bench bench_kinematics.cpp)
target_link_libraries(continuum-bench PRIVATE continuum continuum_warnings benchmark::benchmark)
