# The Python package continuum_planner (docs/python.md): the extension module _core (pybind11
# over the public C++ API) and the package's __init__.py, put together in
# ${CMAKE_BINARY_DIR}/python/continuum_planner so that PYTHONPATH=build/python imports it.
# Built when pybind11 and the Python headers are found; its pytest tests (tests/python) run
# through ctest when pytest and NumPy are importable, and are reported as skipped otherwise.

# Not in a sanitizer build (scripts/sanitize.sh): an instrumented extension module needs the
# sanitizer runtime preloaded into the interpreter, and the module adds no C++ of the core.
if(CONTINUUM_SANITIZED_BUILD)
  message(STATUS "continuum_planner (Python): not built in a sanitizer build")
  return()
endif()

# Debian's interpreter is the one python3-numpy and python3-pytest install for; prefer it over
# another python3 earlier on PATH (e.g. pyenv). -DPython3_EXECUTABLE=... overrides.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()

set(CONTINUUM_PYTHON_SKIP_REASON "")
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  set(CONTINUUM_PYTHON_SKIP_REASON "pybind11-dev or python3-dev not found at configure time")
else()
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest"
                  RESULT_VARIABLE CONTINUUM_PYTHON_TEST_DEPS ERROR_QUIET OUTPUT_QUIET)
  if(NOT CONTINUUM_PYTHON_TEST_DEPS EQUAL 0)
    set(CONTINUUM_PYTHON_SKIP_REASON
        "python3-numpy or python3-pytest not importable by ${Python3_EXECUTABLE}")
  endif()
endif()

set(CONTINUUM_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/continuum_planner)
if(Python3_FOUND AND pybind11_FOUND)
  message(STATUS "continuum_planner (Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION}): "
                 "built into ${CONTINUUM_PYTHON_PACKAGE_DIR}")
  file(GLOB CONTINUUM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  # NO_EXTRAS: no LTO or stripping, so the module links against the ordinary core library.
  pybind11_add_module(continuum_python MODULE NO_EXTRAS ${CONTINUUM_PYTHON_SOURCES})
  set_target_properties(continuum_python PROPERTIES OUTPUT_NAME _core
                        LIBRARY_OUTPUT_DIRECTORY ${CONTINUUM_PYTHON_PACKAGE_DIR})
  target_link_libraries(continuum_python PRIVATE continuum continuum_warnings)
  add_custom_command(TARGET continuum_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
            ${CMAKE_CURRENT_SOURCE_DIR}/continuum_planner/__init__.py
            ${CONTINUUM_PYTHON_PACKAGE_DIR}/__init__.py)
  # cmake --install: the package into PREFIX/lib/python3/dist-packages (Debian's folder for
  # packages of every Python 3 version; on sys.path for the prefix /usr).
  include(GNUInstallDirs)
  set(CONTINUUM_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
      "Folder (relative to the prefix) the Python package continuum_planner is installed into")
  install(TARGETS continuum_python LIBRARY DESTINATION ${CONTINUUM_PYTHON_INSTALL_DIR}/continuum_planner)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/continuum_planner/__init__.py
          DESTINATION ${CONTINUUM_PYTHON_INSTALL_DIR}/continuum_planner)
else()
  message(STATUS "continuum_planner (Python): not built (${CONTINUUM_PYTHON_SKIP_REASON})")
endif()

if(CONTINUUM_BUILD_TESTS)
  if(CONTINUUM_PYTHON_SKIP_REASON STREQUAL "")
    add_test(NAME python_continuum_planner
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${PROJECT_SOURCE_DIR}/tests/python)
    set_tests_properties(python_continuum_planner PROPERTIES TIMEOUT 600 COST 25
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CONTINUUM_CLI=$<TARGET_FILE:continuum-plan>;CONTINUUM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
    # The example script as a smoke test (exit status 0), writing into the build tree.
    add_test(NAME python_example_plan_and_validate
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/plan_and_validate.py
                     ${CMAKE_CURRENT_BINARY_DIR}/example_out)
    # COST: seconds (tests/ctest_costs.cmake), so that ctest -j starts these two early.
    set_tests_properties(python_example_plan_and_validate PROPERTIES TIMEOUT 300 COST 17
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
    # The newcomer's tour written from docs/python.md alone (about 1 s).
    add_test(NAME python_example_01_first_steps
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/01_first_steps.py)
    set_tests_properties(python_example_01_first_steps PROPERTIES TIMEOUT 120
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  else()
    # Reported by ctest as skipped (exit 77), with the reason in its output.
    add_test(NAME python_continuum_planner
             COMMAND ${CMAKE_COMMAND} -E echo "skipped: ${CONTINUUM_PYTHON_SKIP_REASON}")
    set_tests_properties(python_continuum_planner PROPERTIES SKIP_REGULAR_EXPRESSION "skipped: ")
  endif()
endif()
