# SPDX-License-Identifier: MIT
# The jobs' room: a solve from its plan to its results (the memory check, the table, the starts,
# the checkpoints, the wisdom file), written once for the command line and Python, which parse
# their options into a SolveJob and present what it returns.
add_library(fuzzyq_jobs
  src/job_starts.cpp
  src/solve_job.cpp)
add_library(fuzzyq::jobs ALIAS fuzzyq_jobs)
target_include_directories(fuzzyq_jobs PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fuzzyq_jobs
  PUBLIC fuzzyq_engine fuzzyq_io fuzzyq_problems
  PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog $<BUILD_INTERFACE:fuzzyq_flags>)
