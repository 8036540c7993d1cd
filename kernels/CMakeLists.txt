# SPDX-License-Identifier: MIT
# The hot loops over flat arrays. They know nothing of models or partitions; the engine reaches them
# only through the declarations in include/fuzzyq/kernels/. reference/ holds the plain twins that the
# tests use as the oracle.
#
# The sweeps are compiled once per CPU target into a namespace of their own (src/target.hpp), and
# src/dispatch.cpp runs the best copy the CPU has (cpu_target.hpp): one library is fast on every
# x86-64. A build for one CPU (FUZZYQ_NATIVE), without dispatch
# (FUZZYQ_CPU_DISPATCH=OFF: the sanitizer presets, which test the source paths once), with another
# compiler than g++ or for another architecture holds the baseline copy only.
set(fuzzyq_kernel_target_sources
  src/block_gauss_seidel_sweep.cpp
  src/cell_sweep.cpp
  src/expected_sweep.cpp
  src/jacobi_sweep.cpp
  src/gauss_seidel_sweep.cpp)
set(fuzzyq_kernel_reference_sources
  reference/block_gauss_seidel_sweep_reference.cpp
  reference/jacobi_sweep_reference.cpp
  reference/gauss_seidel_sweep_reference.cpp)
# simd9.hpp's vector FMAs: see the comment there. The reference twins keep contraction off.
set_source_files_properties(src/cell_sweep.cpp src/expected_sweep.cpp src/jacobi_sweep.cpp
                            src/gauss_seidel_sweep.cpp
                            src/block_gauss_seidel_sweep.cpp
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")

set(fuzzyq_kernel_targets baseline)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
   AND FUZZYQ_CPU_DISPATCH AND NOT FUZZYQ_NATIVE)
  list(APPEND fuzzyq_kernel_targets avx2 avx512)
endif()
set(FUZZYQ_KERNEL_TARGETS ${fuzzyq_kernel_targets})
set(FUZZYQ_KERNEL_TARGETS ${fuzzyq_kernel_targets} PARENT_SCOPE)

# The sweeps once per target, the baseline's general bodies only where it is not the only copy
# (docs/DESIGN.md, the kernel surface). The reference twins once per rounding: the baseline's
# (multiply and add apart, unless its flags fuse) and the fused one, compiled for avx2, which the
# avx512 copy's sweeps are checked against too (the same source and rounding give the same bits).
fuzzyq_cpu_target_copies(fuzzyq_kernels SOURCES ${fuzzyq_kernel_target_sources} LEAN_BASELINE
                         LINK fuzzyq_flags)
fuzzyq_cpu_target_copies(fuzzyq_kernel_references SOURCES ${fuzzyq_kernel_reference_sources}
                         TARGETS baseline avx2 LINK fuzzyq_flags)

add_library(fuzzyq_kernels STATIC
  src/dispatch.cpp
  src/cell_table.cpp
  src/greedy_actions.cpp
  src/huge_pages.cpp
  src/parallel_blocks.cpp
  src/theta_layout.cpp
  reference/greedy_actions_reference.cpp
  ${fuzzyq_kernels_OBJECTS}
  ${fuzzyq_kernel_references_OBJECTS})
add_library(fuzzyq::kernels ALIAS fuzzyq_kernels)
target_include_directories(fuzzyq_kernels PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_source_files_properties(src/dispatch.cpp PROPERTIES COMPILE_DEFINITIONS
                            "${fuzzyq_kernels_HAVE}")
target_link_libraries(fuzzyq_kernels PUBLIC TBB::tbb PRIVATE $<BUILD_INTERFACE:fuzzyq_flags>)
