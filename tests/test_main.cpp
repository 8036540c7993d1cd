// SPDX-License-Identifier: MIT
// The suite's main: Catch2's, after two things.
//  - Each run gets a scratch directory of its own as TMPDIR (what std::filesystem's
//    temp_directory_path() returns), removed at the end: ctest runs cases and whole suites side by
//    side, and two runs writing one fixed path read each other's half-written files.
//  - The kernels' CPU target, when FUZZYQ_TEST_CPU_TARGET names one (ctest's cpu.<target> entries
//    run the whole suite once per compiled target). A target this CPU cannot run, or the one it
//    runs anyway (the other entries test that one), ends the run with status 4, which ctest
//    reports as skipped.
#define CATCH_CONFIG_RUNNER
#include <stdlib.h>  // mkdtemp, setenv

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include "fuzzyq/kernels/cpu_target.hpp"

int main(int argc, char* argv[]) {
  if (const char* name = std::getenv("FUZZYQ_TEST_CPU_TARGET"); name != nullptr && *name != '\0') {
    const auto target = fuzzyq::kernels::parse_cpu_target(name);
    if (!target) {
      std::fprintf(stderr, "FUZZYQ_TEST_CPU_TARGET=%s: not baseline, avx2 or avx512\n", name);
      return 2;
    }
    if (*target == fuzzyq::kernels::active_cpu_target()) {
      std::fprintf(stderr, "skipped: the %s copy is the one every other entry runs\n", name);
      return 4;
    }
    try {
      fuzzyq::kernels::set_active_cpu_target(*target);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "skipped: %s\n", e.what());
      return 4;
    }
    std::fprintf(stderr, "kernels: the %s copy\n", name);
  }
  std::string scratch = (std::filesystem::temp_directory_path() / "fuzzyq-tests-XXXXXX").string();
  if (mkdtemp(scratch.data()) == nullptr || setenv("TMPDIR", scratch.c_str(), 1) != 0) {
    std::perror("fuzzyq_tests: a scratch directory");
    return 2;
  }
  const int status = Catch::Session().run(argc, argv);
  std::error_code ignored;
  std::filesystem::remove_all(scratch, ignored);
  return status;
}
