// SPDX-License-Identifier: MIT
// Solves the paper's problem through the installed headers and library; exit 0 only on 343 / 339.
#include <cstdio>
#include <fuzzyq/fuzzyq.hpp>

int main() {
  const fuzzyq::Problem p = fuzzyq::navigation_uniform_problem();
  const fuzzyq::TransitionTable t = fuzzyq::compile_transitions(p);
  const auto par = fuzzyq::solve(t, fuzzyq::Variant::parallel, {});
  const auto ser = fuzzyq::solve(t, fuzzyq::Variant::serial, {});
  std::printf("libfuzzyq %s: parallel %d, serial %d\n", fuzzyq::version(), par.iterations,
              ser.iterations);
  return par.iterations == 343 && ser.iterations == 339 ? 0 : 1;
}
