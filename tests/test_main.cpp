// SPDX-License-Identifier: MIT
// The suite's main: Catch2's, after choosing the kernels' CPU target when FUZZYQ_TEST_CPU_TARGET
// names one (ctest's cpu.<target> entries run the whole suite once per compiled target). A target
// this CPU cannot run ends the run with status 4, which ctest reports as skipped.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzzyq/kernels/cpu_target.hpp"

int main(int argc, char* argv[]) {
  if (const char* name = std::getenv("FUZZYQ_TEST_CPU_TARGET"); name != nullptr && *name != '\0') {
    const auto target = fuzzyq::kernels::parse_cpu_target(name);
    if (!target) {
      std::fprintf(stderr, "FUZZYQ_TEST_CPU_TARGET=%s: not baseline, avx2 or avx512\n", name);
      return 2;
    }
    try {
      fuzzyq::kernels::set_active_cpu_target(*target);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "skipped: %s\n", e.what());
      return 4;
    }
    std::fprintf(stderr, "kernels: the %s copy\n", name);
  }
  return Catch::Session().run(argc, argv);
}
