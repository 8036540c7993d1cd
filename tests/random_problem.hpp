// SPDX-License-Identifier: MIT
#pragma once

// Random transition tables for the property tests: every row is a random averager (non-negative
// weights summing to 1 over a few random states), which is all the paper's theory (section 5) uses
// of a fuzzy partition.
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "fuzzyq/stencil_table.hpp"
#include "fuzzyq/transition_table.hpp"
#include "fuzzyq/value_order.hpp"

namespace fuzzyq::test {

struct RandomTableSpec {
  std::size_t states = 40;
  std::size_t actions = 5;
  std::size_t max_entries = 16;
  double max_reward = 10.0;
  double min_reward = 0.0;
  double terminal_fraction = 0.0;
};

inline TransitionTable random_table(std::mt19937_64& rng, const RandomTableSpec& s) {
  std::uniform_int_distribution<std::size_t> n_entries(1, s.max_entries);
  std::uniform_int_distribution<std::int32_t> state(0, static_cast<std::int32_t>(s.states) - 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> reward(s.min_reward, s.max_reward);
  const std::size_t rows = s.states * s.actions;
  std::vector<std::uint64_t> row_ptr{0};
  std::vector<std::int32_t> col;
  std::vector<double> weight, rewards;
  std::vector<std::uint8_t> terminal;
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t n = n_entries(rng);
    std::vector<double> w(n);
    double total = 0.0;
    for (double& v : w) total += (v = unit(rng) + 1e-3);
    for (std::size_t k = 0; k < n; ++k) {
      col.push_back(state(rng));
      weight.push_back(w[k] / total);
    }
    row_ptr.push_back(col.size());
    // Sparse rewards, as in the navigation problem, so that values propagate over many sweeps.
    rewards.push_back(unit(rng) < 0.2 ? reward(rng) : 0.0);
    terminal.push_back(unit(rng) < s.terminal_fraction ? 1 : 0);
  }
  return TransitionTable(s.states, s.actions, std::move(row_ptr), std::move(col), std::move(weight),
                         std::move(rewards), std::move(terminal));
}

inline std::vector<double> random_vector(std::mt19937_64& rng, std::size_t n, double lo,
                                         double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  std::vector<double> v(n);
  for (double& x : v) x = d(rng);
  return v;
}

// A random visit order for block Gauss-Seidel's `blocks` blocks (kernels::BlockOrder): a shuffle
// of the states, regrouped by block.
inline std::vector<std::int32_t> random_block_order(std::mt19937_64& rng, std::size_t states,
                                                    std::size_t blocks) {
  std::vector<std::int32_t> order(states);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  return order_within_blocks(order, blocks);
}

inline double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, a[i] > b[i] ? a[i] - b[i] : b[i] - a[i]);
  return m;
}

}  // namespace fuzzyq::test

namespace fuzzyq::test {

// A random stencil table over a random grid of `dims` dimensions (2 to max_points points each):
// every row's cell is random, and so are its fractions, with exact 0 and 1 mixed in (points on
// centers). With `periodic`, the odd dimensions are periodic: their seam cell (from the last
// center back to the first) is drawn as often as any other.
inline StencilTable random_stencil(std::mt19937_64& rng, std::size_t dims, std::size_t actions,
                                   double terminal_fraction = 0.0, std::size_t max_points = 6,
                                   bool periodic = false) {
  std::uniform_int_distribution<std::size_t> points(2, max_points);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::size_t> n(dims);
  for (auto& v : n) v = points(rng);
  std::vector<std::int64_t> strides(dims), wrap_strides;
  std::size_t states = 1;
  for (std::size_t k = dims; k-- > 0;) {
    strides[k] = static_cast<std::int64_t>(states);
    states *= n[k];
  }
  const auto is_periodic = [&](std::size_t k) { return periodic && k % 2 == 1; };
  if (periodic) {
    for (std::size_t k = 0; k < dims; ++k)
      wrap_strides.push_back(-static_cast<std::int64_t>(n[k] - 1) * strides[k]);
  }
  const std::size_t rows = states * actions;
  std::vector<std::int32_t> base(rows);
  std::vector<double> frac(rows * dims), reward(rows);
  std::vector<std::uint8_t> terminal(terminal_fraction > 0 ? rows : 0), wrap(periodic ? rows : 0);
  for (std::size_t r = 0; r < rows; ++r) {
    std::int64_t b = 0;
    for (std::size_t k = 0; k < dims; ++k) {
      const std::size_t last = is_periodic(k) ? n[k] - 1 : n[k] - 2;
      const std::size_t lower = std::uniform_int_distribution<std::size_t>(0, last)(rng);
      b += static_cast<std::int64_t>(lower) * strides[k];
      if (is_periodic(k) && lower == n[k] - 1) wrap[r] |= static_cast<std::uint8_t>(1U << k);
      const double u = unit(rng);
      frac[r * dims + k] = u < 0.1 ? 0.0 : u > 0.9 ? 1.0 : unit(rng);
    }
    base[r] = static_cast<std::int32_t>(b);
    reward[r] = unit(rng) < 0.2 ? 10.0 * unit(rng) : 0.0;
    if (!terminal.empty()) terminal[r] = unit(rng) < terminal_fraction ? 1 : 0;
  }
  return StencilTable(states, actions, std::move(strides), std::move(base), std::move(frac),
                      std::move(reward), std::move(terminal), std::move(wrap_strides),
                      std::move(wrap));
}

// The same table in CSR form, corners in the stencil's order with zero weights kept: a second,
// independent route to the same sums.
inline TransitionTable stencil_as_csr(const StencilTable& s) {
  const auto v = s.view();
  const std::size_t d = v.dims, corners = std::size_t{1} << d;
  std::vector<std::uint64_t> row_ptr{0};
  std::vector<std::int32_t> col;
  std::vector<double> weight;
  for (std::size_t r = 0; r < s.rows(); ++r) {
    for (std::size_t c = 0; c < corners; ++c) {
      std::int64_t i = v.base[r];
      double w = 1.0;
      for (std::size_t k = 0; k < d; ++k) {
        const bool up = (c >> (d - 1 - k)) & 1U;
        i += up ? v.step(r, k) : 0;
        w *= up ? v.frac[r * d + k] : 1.0 - v.frac[r * d + k];
      }
      col.push_back(static_cast<std::int32_t>(i));
      weight.push_back(w);
    }
    row_ptr.push_back(col.size());
  }
  std::vector<std::uint8_t> terminal(s.rows(), 0);
  for (std::size_t r = 0; r < s.rows(); ++r) terminal[r] = v.is_terminal(r) ? 1 : 0;
  return TransitionTable(s.states(), s.actions(), std::move(row_ptr), std::move(col),
                         std::move(weight), s.reward(), std::move(terminal));
}

inline double max_abs(const std::vector<double>& a) {
  double m = 0.0;
  for (double v : a) m = std::max(m, v > 0 ? v : -v);
  return m;
}

}  // namespace fuzzyq::test
