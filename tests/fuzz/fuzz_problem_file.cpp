// SPDX-License-Identifier: MIT
// libFuzzer target: the problem-file parser and the expression models it builds. A file that
// parses is also stepped once from its first center with every action, so that muParser's
// evaluation runs too. Anything else must be refused with an InputError (or std::invalid_argument);
// a model that parses but cannot be followed from that state (ode45 rejecting every step of
// dynamics that blow up) is a NumericalFailure, which the command line reports with exit 4.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/problems/problem_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const fuzzyq::ProblemDefinition def = fuzzyq::parse_problem_file(text, "fuzz.toml");
    const fuzzyq::Problem& p = def.problem;
    if (p.partition.size() == 0 || p.partition.size() > 100000) return 0;
    std::vector<double> x(p.partition.dims()), next(p.partition.dims());
    p.partition.center(0, x);
    for (std::size_t j = 0; j < p.actions.size() && j < 16; ++j) {
      (void)p.model->step(x, p.actions.action(j), next);
    }
  } catch (const std::invalid_argument&) {
  } catch (const fuzzyq::NumericalFailure&) {
  }
  return 0;
}
