# SPDX-License-Identifier: MIT
add_executable(fuzzyq_cli
  main.cpp
  cli_parse.cpp
  compile_command.cpp
  evaluate_command.cpp
  plot_command.cpp
  policy_source.cpp
  solution_files.cpp
  table_files.cpp
  problem_args.cpp
  logging.cpp
  results_json.cpp
  simulate_command.cpp
  solve_command.cpp)
set_target_properties(fuzzyq_cli PROPERTIES OUTPUT_NAME fuzzyq)
target_link_libraries(fuzzyq_cli PRIVATE fuzzyq::fuzzyq CLI11::CLI11 nlohmann_json::nlohmann_json
                      spdlog::spdlog fuzzyq_flags)
install(TARGETS fuzzyq_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(fuzzyq_cli PRIVATE FUZZYQ_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot.py")
