# SPDX-License-Identifier: MIT
# The distributed solver over MPI (FUZZYQ_WITH_MPI): a library of its own, so that libfuzzyq has no
# MPI dependency unless asked for.
add_library(fuzzyq_distributed
  src/checkpoint_writer.cpp
  src/collective_files.cpp
  src/distributed_solver.cpp
  src/halo_exchange.cpp
  src/local_table.cpp
  src/rank_errors.cpp
  src/solution_writer.cpp)
add_library(fuzzyq::distributed ALIAS fuzzyq_distributed)
target_include_directories(fuzzyq_distributed PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fuzzyq_distributed
  PUBLIC fuzzyq_engine fuzzyq_io MPI::MPI_CXX
  PRIVATE spdlog::spdlog $<BUILD_INTERFACE:fuzzyq_flags>)
