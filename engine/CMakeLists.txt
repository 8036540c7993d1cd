# SPDX-License-Identifier: MIT
configure_file(src/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
add_library(fuzzyq_engine
  src/action_grid.cpp
  src/bellman_residual.cpp
  src/atomic_file.cpp
  src/compiled_model.cpp
  src/consistency_study.cpp
  src/study_grids.cpp
  src/evaluation.cpp
  src/linear_system.cpp
  src/log.cpp
  src/memory.cpp
  src/model.cpp
  src/noise.cpp
  src/npy.cpp
  src/ode45.cpp
  src/npy_header.cpp
  src/partition.cpp
  src/policy.cpp
  src/refinement.cpp
  src/refinement_study.cpp
  src/problem.cpp
  src/product_partition.cpp
  src/simulation.cpp
  src/plan_wisdom.cpp
  src/solver.cpp
  src/variant.cpp
  src/solve_plan.cpp
  src/solve_settings.cpp
  src/solve_option_table.cpp
  src/sweep_loop.cpp
  src/text_file.cpp
  src/thread_count.cpp
  src/sweep_plan.cpp
  src/solver_options.cpp
  src/stencil_table.cpp
  src/stochastic_table.cpp
  src/transition_compiler.cpp
  src/transition_table.cpp
  src/value_order.cpp
  src/verification.cpp
  src/warm_start.cpp
  src/coarse_grid_start.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_library(fuzzyq::engine ALIAS fuzzyq_engine)
target_include_directories(fuzzyq_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Boost (Odeint) is public: fuzzyq/integrators.hpp is a header of templates. Eigen stays inside
# (linear_system.cpp): it parallelises only through OpenMP, which we do not want under oneTBB, and
# it is not vectorized, since its matrices here are a few rows (a model's A and B) and its AVX-512
# packet code trips g++ 12's -Wmaybe-uninitialized inside GCC's own immintrin headers.
target_link_libraries(fuzzyq_engine
  PUBLIC fuzzyq_kernels TBB::tbb fmt::fmt Boost::headers
  PRIVATE spdlog::spdlog nlohmann_json::nlohmann_json $<BUILD_INTERFACE:Eigen3::Eigen> $<BUILD_INTERFACE:fuzzyq_flags>)
target_compile_definitions(fuzzyq_engine PRIVATE EIGEN_DONT_PARALLELIZE EIGEN_DONT_VECTORIZE)
