# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(fuzzyq VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Fuzzy Q-iteration: model-based approximate dynamic programming")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FUZZYQ_BUILD_TESTS "Build the Catch2 test suite" ON)
option(FUZZYQ_BUILD_BENCH "Build the Google Benchmark suites" OFF)
option(FUZZYQ_BUILD_TOOLS "Build the fuzzyq command line" ON)
option(FUZZYQ_WERROR "Treat warnings as errors" OFF)
option(FUZZYQ_NATIVE "Compile for this machine's CPU (-march=native)" OFF)

include(GNUInstallDirs)

find_package(TBB CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(Boost 1.74 CONFIG REQUIRED)

# One place for the flags every target of ours shares.
add_library(fuzzyq_flags INTERFACE)
target_compile_options(fuzzyq_flags INTERFACE
  -Wall -Wextra -Wpedantic
  # Fused multiply-adds are contracted differently in different loops; with contraction off the
  # fast kernels and their reference twins round identically and can be compared bitwise.
  -ffp-contract=off
  # The kernels' 8-lane vector types (GCC vector extensions) make g++ warn that passing them by
  # value would change the ABI without AVX-512; they never cross a library boundary (all inline,
  # internal), so the warning does not apply.
  -Wno-psabi
  $<$<BOOL:${FUZZYQ_WERROR}>:-Werror>
  $<$<BOOL:${FUZZYQ_NATIVE}>:-march=native>)

add_subdirectory(kernels)
add_subdirectory(engine)

if(FUZZYQ_BUILD_TOOLS)
  find_package(CLI11 CONFIG REQUIRED)
  find_package(nlohmann_json CONFIG REQUIRED)
  add_subdirectory(tools/fuzzyq)
endif()

if(FUZZYQ_BUILD_TESTS AND NOT FUZZYQ_BUILD_TOOLS)
  message(FATAL_ERROR "the tests need FUZZYQ_BUILD_TOOLS=ON (they test the command line too)")
endif()
if(FUZZYQ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(FUZZYQ_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Installation: `find_package(fuzzyq)` then link `fuzzyq::fuzzyq`.
include(CMakePackageConfigHelpers)
install(TARGETS fuzzyq fuzzyq_kernels EXPORT fuzzyqTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY engine/include/fuzzyq kernels/include/fuzzyq
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT fuzzyqTargets NAMESPACE fuzzyq::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fuzzyq)
configure_package_config_file(cmake/fuzzyqConfig.cmake.in
        ${CMAKE_CURRENT_BINARY_DIR}/fuzzyqConfig.cmake
        INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fuzzyq)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/fuzzyqConfigVersion.cmake
        COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fuzzyqConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/fuzzyqConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fuzzyq)
