find_package(GTest REQUIRED)

# Scenario ids (comma-separated) that Reproduce.QuickRunProducesTheWholeTable runs; empty = all.
# scripts/sanitize.sh sets one scenario (the whole quick run takes ~13 min under ASan).
set(CONTINUUM_REPRODUCE_TEST_ONLY "" CACHE STRING
    "Scenario ids of the quick reproduce test (comma-separated; empty: every scenario)")
include(GoogleTest)

# One executable per test file: tests/<module>/test_<name>.cpp tests <name> of that module.
# Files named test_ompl_*.cpp also link the OMPL adapter.
# CONTINUUM_TEST_EXCLUDE: a regex of test names (test_<module>) not to build, e.g. "^test_ompl"
# for the sanitizer build of scripts/sanitize.sh; empty = build every test.
set(CONTINUUM_TEST_EXCLUDE "" CACHE STRING "Regex of test executables not to build (empty: none)")
# The sanitizer build (scripts/sanitize.sh) sets this: tests then skip their wall-clock bounds
# (instrumented code at -O1 is several times slower), and nothing else changes.
option(CONTINUUM_SANITIZED_BUILD "The tests run in a sanitizer build (no wall-clock bounds)" OFF)
option(CONTINUUM_TESTS_WAIT_FOR_CLI "Tests that run the CLI depend on building it" ON)
if(CONTINUUM_SANITIZED_BUILD)
  set(CONTINUUM_SANITIZED_VALUE 1)
else()
  set(CONTINUUM_SANITIZED_VALUE 0)
endif()
# Per-test timeout [s]; the sanitizer build raises it (a test there runs several times slower).
set(CONTINUUM_TEST_TIMEOUT 600 CACHE STRING "ctest timeout of each test [s]")
file(GLOB CONTINUUM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
foreach(source ${CONTINUUM_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  if(NOT CONTINUUM_TEST_EXCLUDE STREQUAL "" AND name MATCHES "${CONTINUUM_TEST_EXCLUDE}")
    continue()
  endif()
  if(NOT CONTINUUM_WITH_OMPL AND name MATCHES "^test_ompl")
    continue()
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE continuum continuum_warnings GTest::gtest GTest::gtest_main
    nlohmann_json::nlohmann_json)
  # Shared test helpers: tests/support/*.hpp
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(name MATCHES "^test_ompl")
    target_link_libraries(${name} PRIVATE continuum_ompl fcl)
  endif()
  if(name STREQUAL "test_reproduce")
    # Checks the plots with the CLI's own PNG test (apps/continuum-plan/plots.hpp).
    target_sources(${name} PRIVATE ${PROJECT_SOURCE_DIR}/apps/continuum-plan/plots.cpp)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/apps/continuum-plan)
  endif()
  if(name STREQUAL "test_cli_view")
    # Reads the browser's screenshots (Debian: libpng-dev).
    find_package(PNG REQUIRED)
    target_link_libraries(${name} PRIVATE PNG::PNG)
  endif()
  target_compile_definitions(${name} PRIVATE
    CONTINUUM_CLI_PATH="$<TARGET_FILE:continuum-plan>"
    CONTINUUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CONTINUUM_REPRODUCE_TEST_ONLY="${CONTINUUM_REPRODUCE_TEST_ONLY}"
    CONTINUUM_SANITIZED_BUILD=${CONTINUUM_SANITIZED_VALUE})
  # Only the tests that run the CLI wait for it; a build that runs none of its CLI tests (the
  # ThreadSanitizer step) sets CONTINUUM_TESTS_WAIT_FOR_CLI=OFF and skips building it.
  file(STRINGS ${source} runs_cli REGEX "CONTINUUM_CLI_PATH|cli_runner.hpp")
  if(runs_cli AND CONTINUUM_TESTS_WAIT_FOR_CLI)
    add_dependencies(${name} continuum-plan)
  endif()
  # (The solve() time-limit checks of test_ompl_planners have a generous slack, so that they
  # run alongside other tests; the precise figures are continuum-bench-time-limit's.)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT ${CONTINUUM_TEST_TIMEOUT})
endforeach()

# The longest tests first under `ctest -j` (a fresh build has no cost data of its own).
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/ctest_costs.cmake)

# The core is free of OMPL (docs/architecture.md): no OMPL include anywhere in the core, and
# its public headers need neither FCL nor Boost.
add_test(NAME core_free_of_ompl
  COMMAND sh -c "! grep -rnE '#include <ompl/' include/continuum src && ! grep -rnE '#include <(fcl|boost)/' include/continuum"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The independent checker of trace trajectories (scripts/heldout_check.py, NumPy only): its
# model and negative controls, and one CLI-planned trajectory through it (docs/hardening.md).
set(CONTINUUM_HELDOUT_PYTHON /usr/bin/python3)
if(DEFINED Python3_EXECUTABLE)
  set(CONTINUUM_HELDOUT_PYTHON ${Python3_EXECUTABLE})
endif()
execute_process(COMMAND ${CONTINUUM_HELDOUT_PYTHON} -c "import numpy, pytest"
                RESULT_VARIABLE CONTINUUM_HELDOUT_DEPS ERROR_QUIET OUTPUT_QUIET)
if(CONTINUUM_HELDOUT_DEPS EQUAL 0)
  add_test(NAME heldout_checker
           COMMAND ${CONTINUUM_HELDOUT_PYTHON} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/heldout)
  set_tests_properties(heldout_checker PROPERTIES TIMEOUT 300
    ENVIRONMENT "CONTINUUM_CLI=$<TARGET_FILE:continuum-plan>")
endif()
