# SPDX-License-Identifier: MIT
configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
add_library(fuzzyq
  src/action_grid.cpp
  src/atomic_file.cpp
  src/compiled_model.cpp
  src/evaluation.cpp
  src/model.cpp
  src/navigation.cpp
  src/navigation_problem.cpp
  src/npy.cpp
  src/partition.cpp
  src/policy.cpp
  src/problem.cpp
  src/problem_registry.cpp
  src/product_partition.cpp
  src/simulation.cpp
  src/solver.cpp
  src/solver_options.cpp
  src/stencil_table.cpp
  src/transition_compiler.cpp
  src/transition_table.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_library(fuzzyq::fuzzyq ALIAS fuzzyq)
target_include_directories(fuzzyq PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fuzzyq
  PUBLIC fuzzyq_kernels TBB::tbb fmt::fmt
  PRIVATE spdlog::spdlog Boost::headers $<BUILD_INTERFACE:fuzzyq_flags>)
