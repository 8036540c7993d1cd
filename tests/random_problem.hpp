// SPDX-License-Identifier: MIT
#pragma once

// Random transition tables for the property tests: every row is a random averager (non-negative
// weights summing to 1 over a few random states), which is all the paper's theory (section 5) uses
// of a fuzzy partition.
#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "fuzzyq/transition_table.hpp"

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

inline double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, a[i] > b[i] ? a[i] - b[i] : b[i] - a[i]);
  return m;
}

}  // namespace fuzzyq::test
