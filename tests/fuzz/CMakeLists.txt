# SPDX-License-Identifier: MIT
# libFuzzer targets (FUZZYQ_FUZZ=ON, clang): each feeds arbitrary bytes to one loader or parser,
# under AddressSanitizer and UndefinedBehaviorSanitizer. tests/fuzz/run.sh runs them all from the
# seed corpora under tests/fuzz/seeds/ (plus the shipped problem files); .ci/run does so for about a
# minute each. docs/RELIABILITY.md records what they ran and found.
if(NOT FUZZYQ_BUILD_TOOLS)
  message(FATAL_ERROR "the fuzz targets need FUZZYQ_BUILD_TOOLS=ON (fuzz_cli_parse)")
endif()
foreach(name npy problem_file solution table checkpoint cli_parse)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE fuzzyq::fuzzyq fuzzyq_cli_lib fuzzyq_flags)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
