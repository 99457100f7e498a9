cmake_minimum_required(VERSION 3.16)
project(Deformation_aware_quad_meshing VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # CGAL templates are unusably slow unoptimized; tests run optimized too.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DAQM_BUILD_TOOLS "Build the daqm command-line program" ON)
option(DAQM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DAQM_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(DAQM_BUILD_EXAMPLES "Build the examples" ON)
option(DAQM_FUZZ "Build the libFuzzer program (clang; see doc/fuzzing.md)" OFF)
option(DAQM_WITH_TBB "Use TBB for parallelism when it is found" ON)

find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(DAQM_WITH_TBB)
  find_package(TBB QUIET)
endif()

add_library(Deformation_aware_quad_meshing INTERFACE)
add_library(Deformation_aware_quad_meshing::Deformation_aware_quad_meshing ALIAS Deformation_aware_quad_meshing)
target_include_directories(Deformation_aware_quad_meshing INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(Deformation_aware_quad_meshing INTERFACE cxx_std_17)
target_link_libraries(Deformation_aware_quad_meshing INTERFACE CGAL::CGAL Eigen3::Eigen)
target_compile_definitions(Deformation_aware_quad_meshing INTERFACE CGAL_EIGEN3_ENABLED)
if(TBB_FOUND)
  target_link_libraries(Deformation_aware_quad_meshing INTERFACE TBB::tbb)
  target_compile_definitions(Deformation_aware_quad_meshing INTERFACE CGAL_LINKED_WITH_TBB NOMINMAX)
  message(STATUS "DAQM: TBB found, parallel loops enabled")
else()
  message(STATUS "DAQM: TBB not found, serial loops")
endif()

if(DAQM_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(DAQM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(DAQM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(DAQM_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()
if(DAQM_FUZZ)
  add_subdirectory(fuzz)
endif()

# The reference manual (doxygen and graphviz from Debian): cmake --build build --target doc.
option(DAQM_DOC_WARNINGS_AS_ERRORS "Fail the manual's build on any Doxygen warning" OFF)
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(DAQM_DOC_OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/doc)
  if(DAQM_DOC_WARNINGS_AS_ERRORS)
    set(DAQM_DOC_WARN_AS_ERROR FAIL_ON_WARNINGS)
    set(DAQM_DOC_WARN_LOGFILE "")  # the warnings in the test's output
  else()
    set(DAQM_DOC_WARN_AS_ERROR NO)
  endif()
  set(DAQM_DOC_WARN_LOGFILE ${DAQM_DOC_OUTPUT}/warnings.log)
  configure_file(doc/Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(doc COMMAND ${CMAKE_COMMAND} -E make_directory ${DAQM_DOC_OUTPUT}
                        COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
                    COMMENT "Reference manual in ${DAQM_DOC_OUTPUT}/html" VERBATIM)
  if(DAQM_BUILD_TESTS)
    # The test suite holds the manual to no warning: every public name documented, no broken reference.
    set(DAQM_DOC_OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/doc-check)
    set(DAQM_DOC_WARN_AS_ERROR FAIL_ON_WARNINGS)
    set(DAQM_DOC_WARN_LOGFILE "")  # the warnings in the test's output
    file(MAKE_DIRECTORY ${DAQM_DOC_OUTPUT})
    configure_file(doc/Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile-check @ONLY)
    add_test(NAME manual.no_doxygen_warnings COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile-check)
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS Deformation_aware_quad_meshing EXPORT Deformation_aware_quad_meshingTargets)
install(EXPORT Deformation_aware_quad_meshingTargets
  NAMESPACE Deformation_aware_quad_meshing::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Deformation_aware_quad_meshing)
configure_package_config_file(cmake/Deformation_aware_quad_meshingConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/Deformation_aware_quad_meshingConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Deformation_aware_quad_meshing)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/Deformation_aware_quad_meshingConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/Deformation_aware_quad_meshingConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/Deformation_aware_quad_meshingConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Deformation_aware_quad_meshing)
