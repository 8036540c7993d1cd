// SPDX-License-Identifier: MIT
// libFuzzer target: the solution loader, on any results.json beside a valid theta file of the
// paper's problem. It must load a solution that fits the problem or refuse with InputError or
// IoError; never crash, hang or read outside the solution's directory.
#include <unistd.h>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/npy.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/solution_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzzyq::Problem problem = fuzzyq::navigation_uniform_problem();
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("fuzzyq-fuzz-solution-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    const std::size_t n = problem.partition.size(), m = problem.actions.size();
    fuzzyq::write_npy(d / "theta-parallel.npy", std::vector<double>(n * m, 1.0), n, m);
    fuzzyq::write_npy(d / "theta-serial.npy", std::vector<double>(n * m, 2.0), n, m);
    return d;
  }();
  {
    std::ofstream out(dir / "results.json", std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const fuzzyq::Solution s = fuzzyq::load_solution(dir, problem);
    const auto& theta = s.results.at(s.chosen).theta;
    if (theta.size() != problem.partition.size() * problem.actions.size()) __builtin_trap();
    for (double v : theta) {
      if (!std::isfinite(v)) __builtin_trap();
    }
  } catch (const fuzzyq::InputError&) {
  } catch (const fuzzyq::IoError&) {
  }
  return 0;
}
