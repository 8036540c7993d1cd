// SPDX-License-Identifier: MIT
// Time to solution: every variant on every built-in problem (its own grid and delta) and on the
// 41 x 41 x 21 x 21 navigation grid (to the certified bound 0.49 that the paper's delta = 0.01
// guarantees there), with and without a warm start from a coarser grid. Per run: sweeps, seconds
// of sweeps, the certified bound, and the true error against theta* (solved to a bound of 1e-10
// relative to max|rho| / (1 - gamma)).
// Prints a markdown table (docs/PERFORMANCE.md) and writes nothing else.
//   build/bench/fuzzyq_time_to_solution [--quick]     (--quick: the built-in problems only)
#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/problems/registry.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/warm_start.hpp"

namespace {

using fuzzyq::Variant;

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// compare_orders: the Jacobi variants also in row order (SweepOrder::rows) beside the automatic
// choice.
void run(const std::string& label, const fuzzyq::Problem& problem, fuzzyq::SolverOptions options,
         const std::vector<std::size_t>& warm_grid, bool compare_orders = false) {
  const auto t0 = std::chrono::steady_clock::now();
  const fuzzyq::CompiledModel table = fuzzyq::compile_model(problem);
  const double compile_s = seconds_since(t0);
  // theta* to 1e-10 of the scale of its values (max|rho| / (1 - gamma)): an absolute 1e-10 is
  // below the rounding of the pendulum's values of about 1e4.
  fuzzyq::SolverOptions exact = options;
  exact.bound = 1e-10 * std::max(1.0, problem.model->max_abs_reward() / (1.0 - options.gamma));
  exact.max_iter = 1000000;
  const auto star = fuzzyq::solve(table, Variant::serial_self, exact);
  struct Run {
    Variant variant;
    bool warm;
    fuzzyq::SweepOrder order;
  };
  std::vector<Run> runs;
  for (Variant v : {Variant::parallel, Variant::serial, Variant::parallel_self,
                    Variant::serial_self, Variant::block_gs, Variant::block_gs_self}) {
    const bool jacobi = !fuzzyq::is_serial(v) && !fuzzyq::is_block(v);
    for (bool warm : {false, true}) {
      if (warm && warm_grid.empty()) continue;
      runs.push_back({v, warm, fuzzyq::SweepOrder::automatic});
      if (compare_orders && jacobi) runs.push_back({v, warm, fuzzyq::SweepOrder::rows});
    }
  }
  for (const auto& [v, warm, order] : runs) {
    options.sweep_order = order;
    std::vector<double> theta0;
    double warm_s = 0.0;
    if (warm) {
      const auto w0 = std::chrono::steady_clock::now();
      const auto coarse = fuzzyq::with_uniform_grid(problem, warm_grid);
      const auto r = fuzzyq::solve(fuzzyq::compile_model(coarse), v, options);
      theta0 = fuzzyq::interpolate_theta(coarse, r.theta, problem);
      warm_s = seconds_since(w0);
    }
    const auto r = fuzzyq::solve(table, v, options, {}, theta0);
    std::string name(to_string(v));
    if (warm) {
      std::string g;
      for (std::size_t k = 0; k < warm_grid.size(); ++k)
        g += fmt::format("{}{}", k ? "x" : "", warm_grid[k]);
      name += " from " + g;
    }
    fmt::print("| {} | {} | {} | {} | {:.3f} | {:.3f} | {:.4g} | {:.4g} | {:.2f} |\n", label, name,
               to_string(r.options.sweep_order), r.iterations, r.seconds, r.seconds + warm_s,
               r.error_bound(), max_abs_diff(r.theta, star.theta), compile_s);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  fmt::print(
      "| problem | variant | order | sweeps | sweep s | total s | certified bound | true error | "
      "compile s |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& name : fuzzyq::problem_names()) {
    const auto def = fuzzyq::builtin_definition(name);
    run(name, def.problem, def.options, {});
  }
  if (quick) return 0;
  const auto nav = fuzzyq::builtin_definition("navigation-uniform");
  fuzzyq::SolverOptions o = nav.options;
  o.bound = 0.49;
  run("navigation 41x41x21x21", fuzzyq::with_uniform_grid(nav.problem, {41, 41, 21, 21}), o,
      {21, 21, 11, 11}, true);
  return 0;
}
