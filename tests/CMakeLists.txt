# SPDX-License-Identifier: MIT
find_package(Catch2 CONFIG REQUIRED)
include(Catch)

add_executable(fuzzyq_tests
  test_main.cpp
  action_grid_test.cpp
  block_gauss_seidel_test.cpp
  cell_table_test.cpp
  cli_parse_test.cpp
  evaluation_test.cpp
  figures_test.cpp
  solution_files_test.cpp
  kernels_test.cpp
  navigation_test.cpp
  npy_test.cpp
  ode45_test.cpp
  partition_test.cpp
  policy_test.cpp
  problem_file_test.cpp
  reproduction_test.cpp
  self_rule_test.cpp
  consistency_study_test.cpp
  refinement_test.cpp
  plan_wisdom_test.cpp
  solve_job_test.cpp
  solve_settings_test.cpp
  solve_plan_test.cpp
  solver_test.cpp
  span_certificate_test.cpp
  stochastic_test.cpp
  row_bodies_test.cpp
  stencil_kernels_test.cpp
  sweep_loop_test.cpp
  sweep_order_test.cpp
  determinism_test.cpp
  layouts_test.cpp
  log_test.cpp
  models_test.cpp
  theory_test.cpp
  transition_compiler_test.cpp
  value_order_test.cpp
  verification_test.cpp
)
# The engine's internal headers, for the tests of its decisions (sweep_planner.hpp).
target_include_directories(fuzzyq_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                ${PROJECT_SOURCE_DIR}/engine/src
                                                ${PROJECT_SOURCE_DIR}/io/src)
target_compile_definitions(fuzzyq_tests PRIVATE FUZZYQ_PROBLEMS_DIR="${PROJECT_SOURCE_DIR}/problems"
                                             FUZZYQ_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(fuzzyq_tests PRIVATE fuzzyq::fuzzyq fuzzyq_cli_lib Catch2::Catch2 TBB::tbb spdlog::spdlog
                                           nlohmann_json::nlohmann_json
                                           fuzzyq_flags)
catch_discover_tests(fuzzyq_tests)
# The whole suite once more on each CPU target's copy of the kernels other than the one the
# entries above run (the best this CPU has); that one, and a target the CPU lacks, are skipped.
# One copy alone needs no more runs.
list(LENGTH FUZZYQ_KERNEL_TARGETS copies)
foreach(target IN LISTS FUZZYQ_KERNEL_TARGETS)
  if(copies EQUAL 1)
    break()
  endif()
  add_test(NAME cpu.${target} COMMAND fuzzyq_tests)
  set_tests_properties(cpu.${target} PROPERTIES ENVIRONMENT FUZZYQ_TEST_CPU_TARGET=${target}
                       SKIP_RETURN_CODE 4 LABELS cpu)
endforeach()
# The copies' own instructions stay in their own namespaces (kernels/src/target.hpp).
if(TARGET fuzzyq_kernels_avx2)
  add_test(NAME kernels.target_symbols
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kernels/check_targets.sh
                   $<TARGET_OBJECTS:fuzzyq_kernels_avx2> $<TARGET_OBJECTS:fuzzyq_kernels_avx512>
                   $<TARGET_OBJECTS:fuzzyq_kernel_references_avx2>
           COMMAND_EXPAND_LISTS)
endif()

# The command line, end to end: exit codes, messages, and files that numpy and json parse.
if(FUZZYQ_BUILD_TOOLS)
  find_program(DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  set(cli_test ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh)
  foreach(case solve_outputs bad_problem bad_gamma_high bad_gamma_negative bad_delta
               bad_variant bad_flag bad_theta_missing bad_theta_shape bad_theta_corrupt bad_x0_text
               bad_x0_count simulate_outputs evaluate_outputs plot_outputs bad_solution
               bad_solution_mismatch table_reuse
               problem_file_commands one_state_model bad_problem_file serial_order
               faster_variants solve_plan exit_statuses checkpoint_resume kill_artifacts mat_output bounded_inputs
               study_consistency study_refine)
    add_test(NAME cli.${case}
             COMMAND bash ${cli_test} ${case} $<TARGET_FILE:fuzzyq_cli> ${DEBIAN_PYTHON}
                     ${CMAKE_CURRENT_BINARY_DIR}/cli-work/${case})
    set_tests_properties(cli.${case} PROPERTIES LABELS cli)
  endforeach()
endif()

# The cases of issue 20's probe, each with its expected status under a time limit.
if(FUZZYQ_BUILD_TOOLS)
  add_test(NAME probe.cases
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/probe/probe.sh $<TARGET_FILE:fuzzyq_cli>
                   ${DEBIAN_PYTHON} ${CMAKE_CURRENT_BINARY_DIR}/probe-work)
  set_tests_properties(probe.cases PROPERTIES LABELS probe)
endif()

# Every fuzzyq command line the docs show parses, and every flag a synopsis names exists.
if(FUZZYQ_BUILD_TOOLS)
  add_test(NAME docs.commands
           COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_doc_commands.py
                   $<TARGET_FILE:fuzzyq_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.commands PROPERTIES LABELS docs)
endif()

# The Python module against the library and the command line (python/, docs/PYTHON.md).
if(FUZZYQ_WITH_PYTHON)
  # pytest (Debian's python3-pytest) runs each file; two tests so that ctest runs them side by
  # side. No cache: the source tree stays clean.
  foreach(case module model docs)
    set(file test_fuzzyq.py)
    if(case STREQUAL "model")
      set(file test_model.py)
    elseif(case STREQUAL "docs")
      set(file test_docs.py)
    endif()
    add_test(NAME python.${case}
             COMMAND ${DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/${file})
    set_tests_properties(python.${case} PROPERTIES
      LABELS python
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;FUZZYQ_CLI=$<TARGET_FILE:fuzzyq_cli>")
  endforeach()
  add_test(NAME python.example_paper
           COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/examples/python/paper.py)
  set_tests_properties(python.example_paper PROPERTIES
    LABELS python ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    PASS_REGULAR_EXPRESSION "parallel: 343 sweeps.*serial: 339 sweeps")
  add_test(NAME python.example_car_on_hill
           COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/examples/python/car_on_hill.py
                   --plot ${CMAKE_CURRENT_BINARY_DIR}/car-on-hill-numpy)
  set_tests_properties(python.example_car_on_hill PROPERTIES
    LABELS python ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    PASS_REGULAR_EXPRESSION "numpy model: 32 sweeps, built-in: 32")
  # pip install . (pyproject.toml, python/packaging/fuzzyq_backend.py) into a fresh venv, offline,
  # over this build tree.
  add_test(NAME python.pip_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/pip_install.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR} ${DEBIAN_PYTHON} ${CMAKE_CURRENT_BINARY_DIR}/pip-work
                   $<TARGET_FILE:fuzzyq_cli>)
  set_tests_properties(python.pip_install PROPERTIES LABELS python)
endif()

# The distributed solver against one process: mpirun as root, more ranks than cores.
if(FUZZYQ_WITH_MPI AND FUZZYQ_BUILD_TOOLS)
  foreach(case paper_bitwise larger_bitwise stochastic_bitwise rank_failure rank_memory
               checkpoint_resume warm_starts)
    add_test(NAME mpi.${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_test.sh ${case}
                     $<TARGET_FILE:fuzzyq_cli> ${MPIEXEC_EXECUTABLE} ${DEBIAN_PYTHON}
                     ${CMAKE_CURRENT_BINARY_DIR}/mpi-work/${case})
    # Each starts up to 4 ranks on the machine's cores: one at a time.
    set_tests_properties(mpi.${case} PROPERTIES LABELS mpi RUN_SERIAL TRUE)
  endforeach()
endif()

# Packaging: install, then build a consumer with find_package(fuzzyq) (Ginkgo's test_install), the
# custom-model example, and the consumer again with pkg-config.
add_test(NAME install.find_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/install-work "${CMAKE_CXX_FLAGS}"
                 "${CMAKE_EXE_LINKER_FLAGS}")
set_tests_properties(install.find_package PROPERTIES LABELS install
  PASS_REGULAR_EXPRESSION "ok  : the policy brings the cart to rest.*ok  : the figures of the solution are drawn.*pkg-config build: libfuzzyq [0-9.]+: parallel 343, serial 339.*installed plot: drew with")

# An independent implementation: the SciPy sweep over the table fuzzyq exports must take the
# paper's 343 parallel iterations too.
add_test(NAME scipy.paper_iterations
         COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/bench/scipy_baseline.py
                 --fuzzyq $<TARGET_FILE:fuzzyq_cli> --check --grids "")
set_tests_properties(scipy.paper_iterations PROPERTIES LABELS scipy
                     PASS_REGULAR_EXPRESSION "paper's problem: 343 iterations")
# The same for the span certificate (docs/PERFORMANCE.md): SciPy's Jacobi sweeps, stopped on a
# sweep's span, take the engine's 201 on the paper's problem.
add_test(NAME scipy.span_sweeps
         COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/bench/accelerated_iterations.py
                 --fuzzyq $<TARGET_FILE:fuzzyq_cli> jacobi)
set_tests_properties(scipy.span_sweeps PROPERTIES LABELS scipy
                     PASS_REGULAR_EXPRESSION "\"max_sweeps\": 201,")

# A stochastic model's fixed point (the expectation over its disturbance in every backup) from an
# independent numpy implementation of the model and the backup, against every variant's theta.
add_test(NAME scipy.stochastic_theta
         COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/stochastic/scipy_expectation.py
                 --fuzzyq $<TARGET_FILE:fuzzyq_cli>
                 --problem-file ${CMAKE_CURRENT_SOURCE_DIR}/data/noisy-map.toml)
set_tests_properties(scipy.stochastic_theta PROPERTIES LABELS scipy
                     PASS_REGULAR_EXPRESSION "\"within\": true")

# The longest tests first: ctest -j runs tests in their order on a clean clone (no cost data yet),
# and a long test started last runs alone on one core at the end of the stage (cli.kill_artifacts
# took the last 3 minutes of the ASan stage that way). A COST makes ctest start them first.
foreach(test cli.kill_artifacts cli.checkpoint_resume cli.bounded_inputs mpi.larger_bitwise
             mpi.checkpoint_resume install.find_package cpu.baseline cpu.avx2)
  if(TEST ${test})
    set_tests_properties(${test} PROPERTIES COST 1000)
  endif()
endforeach()
