cmake_minimum_required(VERSION 3.20)
project(continuum_planner VERSION 0.1.0 LANGUAGES CXX)

# Planning and validation for multisection continuum arms. The core library (include/continuum,
# src) is free of OMPL; ompl_ext/ adapts it to OMPL; apps, examples and benchmarks sit on top.

option(CONTINUUM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CONTINUUM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CONTINUUM_BUILD_EXAMPLES "Build the numbered examples" ON)
option(CONTINUUM_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; scripts/fuzz.sh)" OFF)
# OFF: the core, the CLI and their tests only; neither OMPL nor Boost's compiled libraries are
# looked for (the OMPL adapter, its tests, the examples and the OMPL benchmarks are left out).
option(CONTINUUM_WITH_OMPL "Build the OMPL adapter (ompl_ext/) and what uses it" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(fcl 0.7 REQUIRED)
# The core uses Boost's header-only Graph and Math; the OMPL adapter links what OMPL needs.
find_package(Boost 1.74 REQUIRED)
if(CONTINUUM_WITH_OMPL)
  find_package(ompl 1.5 REQUIRED)
  find_package(Boost 1.74 REQUIRED COMPONENTS serialization filesystem system)
endif()
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

# Warnings are errors for the project's own code only; dependencies come in as SYSTEM.
add_library(continuum_warnings INTERFACE)
target_compile_options(continuum_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)

# ---- core library ---------------------------------------------------------------------------
# One folder per module, mirrored in include/continuum/<module>/ and tests/<module>/
# (docs/architecture.md).
file(GLOB_RECURSE CONTINUUM_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(continuum ${CONTINUUM_CORE_SOURCES})
add_library(continuum::continuum ALIAS continuum)
target_include_directories(continuum PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# Private headers of the core (src/common/parallel.hpp, src/io/cache_file.hpp).
target_include_directories(continuum PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(continuum
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE continuum_warnings fcl nlohmann_json::nlohmann_json Boost::headers)

# ---- OMPL adapter ---------------------------------------------------------------------------
if(CONTINUUM_WITH_OMPL)
  file(GLOB CONTINUUM_OMPL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/ompl_ext/src/*.cpp)
  add_library(continuum_ompl ${CONTINUUM_OMPL_SOURCES})
  add_library(continuum::continuum_ompl ALIAS continuum_ompl)
  target_include_directories(continuum_ompl PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/ompl_ext/include>
    $<INSTALL_INTERFACE:include>)
  target_include_directories(continuum_ompl SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
  target_link_libraries(continuum_ompl
    PUBLIC continuum ${OMPL_LIBRARIES} Boost::serialization Boost::filesystem Boost::system
    PRIVATE continuum_warnings fcl)
endif()

# ---- command-line tool ----------------------------------------------------------------------
file(GLOB CONTINUUM_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/continuum-plan/*.cpp)
add_executable(continuum-plan ${CONTINUUM_CLI_SOURCES})
target_link_libraries(continuum-plan PRIVATE continuum continuum_warnings CLI11::CLI11
  nlohmann_json::nlohmann_json)
include(cmake/ViewerAssets.cmake)  # three.js and the `view` page, compiled in

# The soak program (benchmarks/soak.cpp; README "Hardening"): not in ctest, not built by default:
# cmake --build build --target continuum-soak
add_executable(continuum-soak EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/benchmarks/soak.cpp)
target_link_libraries(continuum-soak PRIVATE continuum continuum_warnings)

if(CONTINUUM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CONTINUUM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(CONTINUUM_BUILD_EXAMPLES AND CONTINUUM_WITH_OMPL AND EXISTS ${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
# The Python package (python/, docs/python.md): built when pybind11 and the Python headers are
# found, else left out with a status line.
option(CONTINUUM_WITH_PYTHON "Build the Python package when its dependencies are found" ON)
if(CONTINUUM_WITH_PYTHON)
  add_subdirectory(python)
endif()
if(CONTINUUM_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
include(cmake/ContinuumInstall.cmake)
