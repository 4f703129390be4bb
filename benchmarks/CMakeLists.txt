find_package(benchmark REQUIRED)

# Google Benchmark programs; not part of ctest. See docs/performance.md for the commands.
add_executable(continuum-bench bench_kinematics.cpp)
target_link_libraries(continuum-bench PRIVATE continuum continuum_warnings benchmark::benchmark)

add_executable(continuum-bench-workspace bench_workspace.cpp)
target_link_libraries(continuum-bench-workspace PRIVATE continuum continuum_warnings
  benchmark::benchmark)

add_executable(continuum-bench-dynamics bench_dynamics.cpp)
target_link_libraries(continuum-bench-dynamics PRIVATE continuum continuum_warnings
  benchmark::benchmark)

# The project's own planning benchmark (scenario planning times, layer sizes, BF table builds).
add_executable(continuum-bench-planning bench_planning.cpp)
target_link_libraries(continuum-bench-planning PRIVATE continuum continuum_warnings CLI11::CLI11)

# The default reproduce run's map, BF table and planning phases: wall and CPU time of each.
add_executable(continuum-bench-reproduce-phases bench_reproduce_phases.cpp)
target_link_libraries(continuum-bench-reproduce-phases PRIVATE continuum continuum_warnings
  CLI11::CLI11)

# The programs that compare with OMPL's planners need the adapter.
if(CONTINUUM_WITH_OMPL)
  # OMPL Benchmark of the cube planners against RRT, RRTConnect and PRM (scripts/benchmark_ompl.sh).
  add_executable(continuum-bench-ompl bench_ompl.cpp)
  target_link_libraries(continuum-bench-ompl PRIVATE continuum_ompl continuum continuum_warnings
    CLI11::CLI11)

  # Deng 2019's 1000-case point-to-point test: our planners vs RRTConnect and PRM (docs/performance.md).
  add_executable(continuum-bench-p2p bench_point_to_point.cpp p2p_oracle.cpp)
  target_link_libraries(continuum-bench-p2p PRIVATE continuum_ompl continuum continuum_warnings
    CLI11::CLI11)

  # How closely the cube planners' solve(ptc) keeps its time limit, idle and under load (docs/performance.md).
  add_executable(continuum-bench-time-limit bench_time_limit.cpp)
  target_link_libraries(continuum-bench-time-limit PRIVATE continuum_ompl continuum continuum_warnings
    CLI11::CLI11)
endif()

# The reproduce run's validation and retiming phases on its written trajectories, one thread
# (docs/performance.md).
add_executable(continuum-bench-validation-phases bench_validation_phases.cpp)
target_link_libraries(continuum-bench-validation-phases PRIVATE continuum continuum_warnings)
