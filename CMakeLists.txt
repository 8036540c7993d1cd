# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(fuzzyq VERSION 0.2.0 LANGUAGES CXX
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
option(FUZZYQ_NATIVE "Compile for this machine's CPU (-march=native) instead of dispatching" OFF)
option(FUZZYQ_CPU_DISPATCH
       "Kernels compiled per CPU target (baseline, AVX2, AVX-512), the best run (g++, x86-64)" ON)
option(FUZZYQ_WITH_MPI "Build the distributed solver and `mpirun fuzzyq solve` (Open MPI)" OFF)
# The Python module (python/, docs/PYTHON.md), against Debian's python3 (which has numpy): on
# wherever pybind11 is installed.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
option(FUZZYQ_WITH_PYTHON "Build the Python module fuzzyq (pybind11)" ${pybind11_FOUND})
option(FUZZYQ_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; sanitizers address,undefined)"
       OFF)
set(FUZZYQ_SANITIZE "" CACHE STRING
    "Sanitizers for every target, as -fsanitize= takes them: address,undefined or thread")

# Sanitizers and fuzzing instrument every target of ours, so they are set before the layers.
if(FUZZYQ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FUZZYQ_FUZZ needs clang's libFuzzer: configure with CXX=clang++-14")
  endif()
  if(NOT FUZZYQ_SANITIZE)
    set(FUZZYQ_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(FUZZYQ_SANITIZE)
  add_compile_options(-fsanitize=${FUZZYQ_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${FUZZYQ_SANITIZE})
endif()

include(GNUInstallDirs)

find_package(TBB CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(Boost 1.74 CONFIG REQUIRED)
find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(muparser CONFIG REQUIRED)
# matio (solutions as .mat files) has no CMake package on Debian: pkg-config finds it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
# xxHash (a compiled table's array checksums) has none either.
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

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

# The layers, each a target of its own: kernels <- engine <- io, problems <- jobs <- tools.
include(cmake/FuzzyqCpuTargets.cmake)  # the kernels' copies per CPU target
add_subdirectory(kernels)
add_subdirectory(engine)
add_subdirectory(io)
add_subdirectory(problems)
add_subdirectory(jobs)
if(FUZZYQ_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_subdirectory(distributed)
endif()

# What users link: the whole library.
add_library(fuzzyq INTERFACE)
add_library(fuzzyq::fuzzyq ALIAS fuzzyq)
target_link_libraries(fuzzyq INTERFACE fuzzyq_engine fuzzyq_io fuzzyq_problems fuzzyq_jobs)
target_include_directories(fuzzyq INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

if(FUZZYQ_WITH_PYTHON)
  find_package(pybind11 2.10 CONFIG REQUIRED)
  add_subdirectory(python)
endif()

if(FUZZYQ_BUILD_TOOLS)
  find_package(CLI11 CONFIG REQUIRED)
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

if(FUZZYQ_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installation: `find_package(fuzzyq)` then link `fuzzyq::fuzzyq`.
include(CMakePackageConfigHelpers)
# Exported as fuzzyq::engine, fuzzyq::io, ... (the names the build tree's aliases have).
foreach(layer kernels engine io problems jobs)
  set_target_properties(fuzzyq_${layer} PROPERTIES EXPORT_NAME ${layer})
endforeach()
set(fuzzyq_installed_targets fuzzyq fuzzyq_engine fuzzyq_io fuzzyq_problems fuzzyq_jobs
    fuzzyq_kernels)
if(FUZZYQ_WITH_MPI)
  set_target_properties(fuzzyq_distributed PROPERTIES EXPORT_NAME distributed)
  list(APPEND fuzzyq_installed_targets fuzzyq_distributed)
  install(DIRECTORY distributed/include/fuzzyq DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
install(TARGETS ${fuzzyq_installed_targets}
        EXPORT fuzzyqTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/fuzzyq engine/include/fuzzyq kernels/include/fuzzyq io/include/fuzzyq
                  problems/include/fuzzyq jobs/include/fuzzyq
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The drawing script of fuzzyq plot and fuzzyq::draw_figures (found as ../share/fuzzyq/plot.py
# from the program, so an installed prefix draws with the source tree gone).
install(PROGRAMS tools/plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/fuzzyq)
# The shipped problem files, for `fuzzyq solve --problem-file` after an install.
install(DIRECTORY problems/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fuzzyq/problems
        FILES_MATCHING PATTERN "*.toml")
# pkg-config, for builds without CMake: the static libraries in link order, and the libraries
# they need (oneTBB, fmt, toml++, muParser; the rest are header-only).
# The prefix is found relative to the .pc file, so that the package can be installed anywhere.
file(RELATIVE_PATH FUZZYQ_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
configure_file(cmake/fuzzyq.pc.in ${CMAKE_CURRENT_BINARY_DIR}/fuzzyq.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fuzzyq.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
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
