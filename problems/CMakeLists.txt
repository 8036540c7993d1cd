# SPDX-License-Identifier: MIT
# The problems' room: the built-in models, one .hpp/.cpp pair each, and their registry; the problem
# files (*.toml beside this file) and the expression models they may define.
add_library(fuzzyq_problems
  src/car_on_hill.cpp
  src/dc_motor.cpp
  src/expression_model.cpp
  src/navigation.cpp
  src/pendulum_swingup.cpp
  src/problem_file.cpp
  src/registry.cpp)
add_library(fuzzyq::problems ALIAS fuzzyq_problems)
target_include_directories(fuzzyq_problems PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fuzzyq_problems
  PUBLIC fuzzyq_engine
  PRIVATE tomlplusplus::tomlplusplus muparser::muparser $<BUILD_INTERFACE:fuzzyq_flags>)
