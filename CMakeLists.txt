cmake_minimum_required(VERSION 3.20)
project(bdem VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Header-only bonded discrete element library for concrete under cyclic loading")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(BDEM_BUILD_TESTS "Build the CTest suite" ${PROJECT_IS_TOP_LEVEL})
option(BDEM_BUILD_EXAMPLES "Build the example drivers" ${PROJECT_IS_TOP_LEVEL})
option(BDEM_BUILD_BENCHMARKS "Build the micro-benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(BDEM_BUILD_FUZZERS "Build the libFuzzer targets of the input readers (fuzz/, clang only)" OFF)
option(BDEM_BUILD_LAMMPS "Build lmp_bdem, LAMMPS with bdem's bond laws (needs liblammps-dev, MPI)" OFF)
option(BDEM_USE_CGAL "Use CGAL where it is found" ON)
option(BDEM_USE_OPENMP "Use OpenMP where it is found" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(bdem INTERFACE)
add_library(bdem::bdem ALIAS bdem)
target_compile_features(bdem INTERFACE cxx_std_20)
target_include_directories(bdem INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bdem INTERFACE Eigen3::Eigen)

set(BDEM_HAS_CGAL 0)
if(BDEM_USE_CGAL)
  find_package(CGAL QUIET)
  if(CGAL_FOUND)
    set(BDEM_HAS_CGAL 1)
    target_link_libraries(bdem INTERFACE CGAL::CGAL)
    target_compile_definitions(bdem INTERFACE BDEM_HAS_CGAL=1)
  endif()
endif()
set(BDEM_HAS_OPENMP 0)
if(BDEM_USE_OPENMP)
  find_package(OpenMP QUIET COMPONENTS CXX)
  if(OpenMP_CXX_FOUND)
    set(BDEM_HAS_OPENMP 1)
    target_link_libraries(bdem INTERFACE OpenMP::OpenMP_CXX)
  endif()
endif()
message(STATUS "bdem: CGAL ${BDEM_HAS_CGAL}, OpenMP ${BDEM_HAS_OPENMP}")

# Install the headers and an exported package so that another project can
# find_package(bdem CONFIG REQUIRED) and link bdem::bdem.
install(DIRECTORY include/bdem DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS bdem EXPORT bdemTargets)
install(EXPORT bdemTargets NAMESPACE bdem:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bdem)
configure_package_config_file(cmake/bdemConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/bdemConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bdem)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bdemConfigVersion.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bdemConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/bdemConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/bdem)

# Flags of the drivers, tests and benchmarks built here (not imposed on users).
add_library(bdem_dev_flags INTERFACE)
target_compile_options(bdem_dev_flags INTERFACE -Wall -Wextra -Wpedantic)

if(BDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BDEM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(BDEM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(BDEM_BUILD_LAMMPS)
  add_subdirectory(examples/lammps)
endif()
if(BDEM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
