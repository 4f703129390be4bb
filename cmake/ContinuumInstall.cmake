# Install rules and the CMake package `continuum_planner`:
#   find_package(continuum_planner 0.1 REQUIRED COMPONENTS core)   # neither OMPL nor Boost's
#   target_link_libraries(app PRIVATE continuum_planner::continuum)  # compiled libraries needed
#   find_package(continuum_planner 0.1 REQUIRED)                   # every installed component
#   target_link_libraries(app PRIVATE continuum_planner::continuum_ompl)   # core + OMPL adapter
# Components: core (continuum) and ompl (continuum_ompl; only when built with CONTINUUM_WITH_OMPL).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CONTINUUM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/continuum_planner)

install(TARGETS continuum continuum_warnings
  EXPORT continuum_plannerCoreTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT continuum_plannerCoreTargets NAMESPACE continuum_planner::
  DESTINATION ${CONTINUUM_CMAKE_DIR})
if(CONTINUUM_WITH_OMPL)
  install(TARGETS continuum_ompl
    EXPORT continuum_plannerOmplTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/ompl_ext/include/continuum_ompl
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT continuum_plannerOmplTargets NAMESPACE continuum_planner::
    DESTINATION ${CONTINUUM_CMAKE_DIR})
endif()
install(TARGETS continuum-plan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/continuum DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/continuum_plannerConfig.cmake.in
  ${PROJECT_BINARY_DIR}/continuum_plannerConfig.cmake
  INSTALL_DESTINATION ${CONTINUUM_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/continuum_plannerConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/continuum_plannerConfig.cmake
  ${PROJECT_BINARY_DIR}/continuum_plannerConfigVersion.cmake
  DESTINATION ${CONTINUUM_CMAKE_DIR})

# The package tests: install into a temporary prefix, then configure, build and run a tiny
# consumer project that uses find_package(continuum_planner): with the OMPL adapter, and core
# only (its configure step may not find OMPL: CMAKE_DISABLE_FIND_PACKAGE_ompl).
if(CONTINUUM_BUILD_TESTS)
  set(CONTINUUM_CONSUMER_COMPONENTS core)
  if(CONTINUUM_WITH_OMPL)
    list(APPEND CONTINUUM_CONSUMER_COMPONENTS ompl)
  endif()
  foreach(component ${CONTINUUM_CONSUMER_COMPONENTS})
    add_test(NAME install_consumer_${component}
      COMMAND ${PROJECT_SOURCE_DIR}/tests/install_consumer/run.sh ${PROJECT_BINARY_DIR}
              ${PROJECT_SOURCE_DIR}/tests/install_consumer ${CMAKE_COMMAND}
              "-DCONSUMER_COMPONENT=${component}"
              # the consumer is built with this build's compiler flags (e.g. a sanitizer's)
              "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}" "-DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
              "-DCMAKE_EXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}")
    # COST: about its seconds, so that ctest -j starts it early (tests/ctest_costs.cmake).
    set_tests_properties(install_consumer_${component} PROPERTIES TIMEOUT 300 COST 8)
  endforeach()
endif()
