// SPDX-License-Identifier: MIT
// How many sweeps of the parallel (Jacobi) variant each a-posteriori certificate needs to certify
// a bound on the navigation problem: the contraction bound the solver stops on, gamma ||d||_inf /
// (1 - gamma) with d = theta_k - theta_k-1, and McQueen and Porteus's span bound, gamma (max d -
// min d) / (2 (1 - gamma)), which holds for the midpoint theta_k + gamma (max d + min d) /
// (2 (1 - gamma)) when the mapping commutes with adding a constant (no terminal rows, weights
// summing to 1, the paper's rule: true here). Sweep counts, not seconds: they are the same on
// every machine.
//   build/bench/fuzzyq_span_bound [grid e.g. 41,41,21,21] [bound, default 0.49]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

int main(int argc, char** argv) {
  std::vector<std::size_t> grid = {41, 41, 21, 21};
  if (argc > 1) {
    grid.clear();
    for (const char* p = argv[1]; *p != '\0';) {
      char* end = nullptr;
      grid.push_back(std::strtoul(p, &end, 10));
      p = *end == ',' ? end + 1 : end;
    }
  }
  const double bound = argc > 2 ? std::atof(argv[2]) : 0.49;
  const fuzzyq::Problem p = fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), grid);
  const fuzzyq::CompiledModel table = fuzzyq::compile_model(p);
  fuzzyq::SolverOptions o;
  o.bound = bound;
  o.max_iter = 100000;
  const double f = o.gamma / (1.0 - o.gamma);
  std::vector<double> previous(table.rows(), 0.0);
  int span_first = 0;
  const auto r = fuzzyq::solve(
      table, fuzzyq::Variant::parallel, o, [&](const fuzzyq::IterationReport& report) {
        const std::vector<double> theta = report.theta();
        double lo = INFINITY, hi = -INFINITY;
        for (std::size_t i = 0; i < theta.size(); ++i) {
          lo = std::min(lo, theta[i] - previous[i]);
          hi = std::max(hi, theta[i] - previous[i]);
        }
        previous = theta;
        if (span_first == 0 && f * (hi - lo) / 2 <= bound) {
          span_first = report.iteration;
          std::printf("sweep %d: d in [%.6g, %.6g]: contraction bound %.4g, span bound %.4g\n",
                      report.iteration, lo, hi, f * std::max(-lo, hi), f * (hi - lo) / 2);
        }
        return fuzzyq::ObserverAction::proceed;
      });
  std::printf(
      "%zu rows, gamma %g, bound %g: the contraction bound after %d sweeps, the span bound "
      "after %d\n",
      table.rows(), o.gamma, bound, r.iterations, span_first);
}
