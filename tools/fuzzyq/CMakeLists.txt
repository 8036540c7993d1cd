# SPDX-License-Identifier: MIT
# The command line's own pieces (file formats, option parsing) are a library, so the tests reach them.
add_library(fuzzyq_cli_lib STATIC
  checkpointer.cpp
  cli_parse.cpp
  logging.cpp
  policy_source.cpp
  problem_args.cpp
  results_json.cpp)
target_include_directories(fuzzyq_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fuzzyq_cli_lib PUBLIC fuzzyq::fuzzyq CLI11::CLI11 nlohmann_json::nlohmann_json
                      spdlog::spdlog PRIVATE fuzzyq_flags)

add_executable(fuzzyq_cli
  main.cpp
  compile_command.cpp
  evaluate_command.cpp
  plot_command.cpp
  problems_command.cpp
  simulate_command.cpp
  solve_command.cpp
  study_args.cpp
  study_command.cpp
  verify_command.cpp
  refine_study_command.cpp)
set_target_properties(fuzzyq_cli PROPERTIES OUTPUT_NAME fuzzyq)
target_link_libraries(fuzzyq_cli PRIVATE fuzzyq_cli_lib fuzzyq_flags)
# Under mpirun, `fuzzyq solve` runs distributed (solve_distributed.cpp).
if(FUZZYQ_WITH_MPI)
  target_sources(fuzzyq_cli PRIVATE solve_distributed.cpp)
  target_link_libraries(fuzzyq_cli PRIVATE fuzzyq::distributed)
  target_compile_definitions(fuzzyq_cli PRIVATE FUZZYQ_WITH_MPI=1)
endif()
install(TARGETS fuzzyq_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
