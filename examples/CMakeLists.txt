# Numbered examples for OMPL users (built with CONTINUUM_WITH_OMPL): examples/NN_name.cpp -> executable example_NN_name.
# Each also runs as a ctest smoke test (exit status 0).
file(GLOB CONTINUUM_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*.cpp)
foreach(source ${CONTINUUM_EXAMPLE_SOURCES})
  get_filename_component(stem ${source} NAME_WE)
  set(name example_${stem})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE continuum_ompl continuum continuum_warnings)
  if(CONTINUUM_BUILD_TESTS)
    add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(${name} PROPERTIES TIMEOUT 120)
  endif()
endforeach()
