// SPDX-License-Identifier: MIT
// How the order of a Gauss-Seidel sweep trades sweeps for speed on the navigation problem: the
// serial self rule (one thread, the kernels' own sweep over a chosen visit order, in the theta
// layout the serial variant takes) to the contraction bound, in index order, alternating forward
// and reversed, and in decreasing order of a coarse solution's state value (whole, or in value
// bands each swept in index order), from theta_0 = 0 and from the coarse solution interpolated (the
// warm start). Beside them the parallel variant under the span certificate, as `fuzzyq solve
// --certificate span` runs it. Information travels one step of the dynamics per Jacobi sweep; a
// Gauss-Seidel sweep in the order the values flow carries it across the grid at once, at the price
// of a scattered order.
//   build/bench/fuzzyq_gauss_seidel_orders [grid, default 41,41,21,21] [coarse, default
//   21,21,11,11]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>
#include <variant>
#include <vector>

#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/warm_start.hpp"

namespace {

std::vector<std::size_t> parse_grid(const char* p) {
  std::vector<std::size_t> grid;
  while (*p != '\0') {
    char* end = nullptr;
    grid.push_back(std::strtoul(p, &end, 10));
    p = *end == ',' ? end + 1 : end;
  }
  return grid;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The states in decreasing order of their value max_j theta_ij; with bands > 0, in decreasing
// value band (equal widths over the values' range), each band in index order.
std::vector<std::int32_t> value_order(const std::vector<double>& theta, std::size_t actions,
                                      int bands) {
  const std::size_t states = theta.size() / actions;
  std::vector<double> key(states);
  for (std::size_t s = 0; s < states; ++s)
    key[s] = *std::max_element(theta.begin() + s * actions, theta.begin() + (s + 1) * actions);
  if (bands > 0) {
    const auto [lo, hi] = std::minmax_element(key.begin(), key.end());
    const double low = *lo, width = (*hi - *lo) / bands;
    for (double& k : key) k = std::min(std::floor((k - low) / width), bands - 1.0);
  }
  std::vector<std::int32_t> order(states);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::int32_t a, std::int32_t b) { return key[a] > key[b]; });
  return order;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::size_t> grid = parse_grid(argc > 1 ? argv[1] : "41,41,21,21");
  const std::vector<std::size_t> coarse_grid = parse_grid(argc > 2 ? argv[2] : "21,21,11,11");
  const fuzzyq::Problem fine =
      fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), grid);
  const fuzzyq::Problem coarse =
      fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), coarse_grid);
  const fuzzyq::CompiledModel model = fuzzyq::compile_model(fine);
  const auto& table = std::get<fuzzyq::StencilTable>(model.table());
  const std::size_t actions = model.actions();
  fuzzyq::SolverOptions o;
  o.bound = 0.49;
  o.max_iter = 100000;

  o.certificate = fuzzyq::Certificate::span;
  auto t0 = std::chrono::steady_clock::now();
  const fuzzyq::SolveResult c =
      fuzzyq::solve(fuzzyq::compile_model(coarse), fuzzyq::Variant::parallel, o);
  const std::vector<double> warm = fuzzyq::interpolate_theta(coarse, c.theta, fine);
  const double warm_seconds = seconds_since(t0);
  const fuzzyq::SolveResult jacobi = fuzzyq::solve(model, fuzzyq::Variant::parallel, o);
  const fuzzyq::SolveResult jacobi_warm =
      fuzzyq::solve(model, fuzzyq::Variant::parallel, o, {}, warm);
  std::printf("%zu rows; coarse %zu rows: %d sweeps, %.2f s with its compile and interpolation\n",
              model.rows(), c.theta.size(), c.iterations, warm_seconds);
  std::printf("%-34s %6s %6s %10s %10s\n", "order (serial self rule)", "start", "sweeps", "s/sweep",
              "seconds");
  std::printf("%-34s %6s %6d %10.4f %10.3f\n", "parallel, span certificate", "zero",
              jacobi.iterations, jacobi.seconds / jacobi.iterations, jacobi.seconds);
  std::printf("%-34s %6s %6d %10.4f %10.3f\n", "parallel, span certificate", "warm",
              jacobi_warm.iterations, jacobi_warm.seconds / jacobi_warm.iterations,
              jacobi_warm.seconds);

  struct Order {
    std::string name;
    std::vector<std::int32_t> forward, backward;  // backward empty: forward every sweep
  };
  std::vector<std::int32_t> index(model.states());
  std::iota(index.begin(), index.end(), 0);
  std::vector<Order> orders;
  orders.push_back({"index", index, {}});
  orders.push_back({"index, alternately reversed", index, {index.rbegin(), index.rend()}});
  for (int bands : {10, 40})
    orders.push_back({"coarse value, " + std::to_string(bands) + " bands",
                      value_order(warm, actions, bands),
                      {}});
  orders.push_back({"coarse value", value_order(warm, actions, 0), {}});

  const double target = o.bound * (1.0 - o.gamma) / o.gamma;  // the contraction bound's delta
  const fuzzyq::kernels::ThetaLayout layout =
      fuzzyq::kernels::preferred_theta_layout(table.view(), actions);
  std::printf("Gauss-Seidel theta layout: %s\n",
              layout == fuzzyq::kernels::ThetaLayout::split9 ? "split9" : "row-major");
  for (const Order& order : orders) {
    for (const bool from_warm : {false, true}) {
      std::vector<double> theta(model.rows(), 0.0);
      if (from_warm) fuzzyq::kernels::to_theta_layout(layout, actions, warm, theta);
      double total = 0.0;
      int sweeps = 0;
      double delta = INFINITY;
      while (delta > target && sweeps < 1000) {
        const auto& states =
            !order.backward.empty() && sweeps % 2 == 1 ? order.backward : order.forward;
        t0 = std::chrono::steady_clock::now();
        delta = fuzzyq::kernels::gauss_seidel_sweep(table.view(), actions, o.gamma, theta, layout,
                                                    {states, {}}, fuzzyq::kernels::RowRule::self);
        total += seconds_since(t0);
        ++sweeps;
      }
      std::printf("%-34s %6s %6d %10.4f %10.3f%s\n", order.name.c_str(),
                  from_warm ? "warm" : "zero", sweeps, total / sweeps, total,
                  delta > target ? "  (not certified)" : "");
    }
  }
}
