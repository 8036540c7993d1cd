# SPDX-License-Identifier: MIT
# Saved solutions and compiled tables on disk (docs/FORMATS.md). JSON stays in this target: the
# engine and the kernels never see it.
add_library(fuzzyq_io
  src/checkpoint_files.cpp
  src/problem_identity.cpp
  src/solution_files.cpp
  src/table_files.cpp)
add_library(fuzzyq::io ALIAS fuzzyq_io)
target_include_directories(fuzzyq_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fuzzyq_io
  PUBLIC fuzzyq_engine
  PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:fuzzyq_flags>)
