# SPDX-License-Identifier: MIT
# The hot loops over flat arrays. They know nothing of models or partitions; the engine reaches them
# only through the declarations in include/fuzzyq/kernels/. reference/ holds the plain twins that the
# tests use as the oracle.
add_library(fuzzyq_kernels STATIC
  src/block_gauss_seidel_sweep.cpp
  src/cell_sweep.cpp
  src/cell_table.cpp
  src/jacobi_sweep.cpp
  src/gauss_seidel_sweep.cpp
  src/greedy_actions.cpp
  src/huge_pages.cpp
  src/theta_layout.cpp
  reference/block_gauss_seidel_sweep_reference.cpp
  reference/jacobi_sweep_reference.cpp
  reference/gauss_seidel_sweep_reference.cpp
  reference/greedy_actions_reference.cpp)
add_library(fuzzyq::kernels ALIAS fuzzyq_kernels)
target_include_directories(fuzzyq_kernels PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# simd9.hpp's vector FMAs: see the comment there. The reference twins keep contraction off.
set_source_files_properties(src/cell_sweep.cpp src/jacobi_sweep.cpp src/gauss_seidel_sweep.cpp
                            src/block_gauss_seidel_sweep.cpp
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
target_link_libraries(fuzzyq_kernels PUBLIC TBB::tbb PRIVATE $<BUILD_INTERFACE:fuzzyq_flags>)
