# SPDX-License-Identifier: MIT
find_package(benchmark CONFIG REQUIRED)
add_executable(fuzzyq_bench_paper paper_bench.cpp)
target_link_libraries(fuzzyq_bench_paper PRIVATE fuzzyq::fuzzyq benchmark::benchmark_main fuzzyq_flags)
add_executable(fuzzyq_bench_sweep sweep_bench.cpp)
target_link_libraries(fuzzyq_bench_sweep PRIVATE fuzzyq::fuzzyq benchmark::benchmark_main fuzzyq_flags)
