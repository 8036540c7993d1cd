// SPDX-License-Identifier: MIT
#include "fuzzyq/verification.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <variant>
#include <vector>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The first difference between row `row` of `table` and the sample `r` of `s`, as text; empty when
// they agree. Memberships are formed as build_csr and build_stencil form them.
template <class Table>
std::string row_difference(const Table& table, const ModelSamples& s, std::size_t r,
                           std::size_t row, const ProductPartition& part) {
  const std::size_t d = s.dims;
  const std::span<const double> next(s.next.data() + r * d, d);
  if (!same_bits(table.reward()[row], s.reward[r])) {
    return fmt::format("its reward is {}, the model's {}", table.reward()[row], s.reward[r]);
  }
  const std::uint8_t flag = table.terminal().empty() ? 0 : table.terminal()[row];
  if (flag != s.terminal[r]) {
    return fmt::format("its terminal flag is {}, the model's {}", flag, s.terminal[r]);
  }
  if constexpr (std::is_same_v<Table, StencilTable>) {
    std::vector<double> frac(d);
    const auto cell = part.cell(next, frac);
    if (table.base()[row] != static_cast<std::int32_t>(cell.base)) {
      return fmt::format("its base state is {}, the model's next state [{}] gives {}",
                         table.base()[row], fmt::join(next, ", "), cell.base);
    }
    for (std::size_t k = 0; k < d; ++k) {
      if (!same_bits(table.frac()[row * d + k], frac[k])) {
        return fmt::format(
            "its fraction in dimension {} is {}, the model's next state [{}] gives {}", k,
            table.frac()[row * d + k], fmt::join(next, ", "), frac[k]);
      }
    }
    const std::uint8_t wrap = table.wrap().empty() ? 0 : table.wrap()[row];
    if (wrap != static_cast<std::uint8_t>(cell.wrap)) {
      return fmt::format("its wrap flags are {}, the model's next state gives {}", wrap, cell.wrap);
    }
  } else {
    std::vector<std::int32_t> idx(part.max_nonzeros());
    std::vector<double> deg(part.max_nonzeros());
    const std::size_t n = part.membership(next, idx, deg);
    const std::size_t begin = table.row_ptr()[row], end = table.row_ptr()[row + 1];
    if (end - begin != n) {
      return fmt::format("it has {} memberships, the model's next state [{}] {}", end - begin,
                         fmt::join(next, ", "), n);
    }
    for (std::size_t m = 0; m < n; ++m) {
      using Weight = typename std::decay_t<decltype(table.weight())>::value_type;
      if (table.col()[begin + m] != idx[m] ||
          table.weight()[begin + m] != static_cast<Weight>(deg[m])) {
        return fmt::format(
            "its membership {} is state {} with {}, the model's next state [{}] "
            "gives state {} with {}",
            m, table.col()[begin + m], table.weight()[begin + m], fmt::join(next, ", "), idx[m],
            static_cast<Weight>(deg[m]));
      }
    }
  }
  return {};
}

// The runs of consecutive states checked: [first, end) pairs, sorted and disjoint.
std::vector<std::pair<std::size_t, std::size_t>> state_runs(std::size_t states, std::size_t actions,
                                                            std::size_t sample,
                                                            std::uint64_t seed) {
  const std::size_t want_states = (sample + actions - 1) / std::max<std::size_t>(actions, 1);
  if (sample == 0 || want_states >= states) return {{0, states}};
  const std::size_t runs = std::min<std::size_t>(64, want_states);
  const std::size_t length = (want_states + runs - 1) / runs;
  // Each run in its own stretch of the states, at a random place within it: spread over the whole
  // table, and not where an editor could know in advance.
  std::mt19937_64 rng(seed);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  const std::size_t stretch = states / runs;
  for (std::size_t k = 0; k < runs; ++k) {
    const std::size_t lo = k * stretch;
    const std::size_t room = stretch > length ? stretch - length : 0;
    const std::size_t first = lo + (room > 0 ? rng() % (room + 1) : 0);
    out.emplace_back(first, std::min(states, first + std::min(length, stretch)));
  }
  return out;
}

}  // namespace

ThetaVerdict verify_theta(const CompiledModel& model, std::span<const double> theta, double gamma,
                          double claimed_bound, const std::string& what, int threads) {
  const auto began = std::chrono::steady_clock::now();
  if (!(gamma >= 0.0 && gamma < 1.0)) {
    throw InputError(fmt::format("{}: gamma = {} is not in [0, 1)", what, gamma));
  }
  if (!(claimed_bound >= 0.0)) {
    throw InputError(fmt::format("{}: its bound {} is not a bound", what, claimed_bound));
  }
  SolverOptions one;
  one.gamma = gamma;
  one.delta = std::numeric_limits<double>::min();
  one.max_iter = 1;
  one.threads = threads;
  one.plan = PlanMode::estimate;
  const SolveResult swept = solve(model, Variant::parallel, one, {}, theta);
  ThetaVerdict v;
  v.residual = swept.deltas.at(0);
  v.claimed_bound = claimed_bound;
  v.lower_bound = v.residual / (1.0 + gamma);
  v.certified_bound = v.residual / (1.0 - gamma);
  double largest = 1.0;
  for (double t : theta) largest = std::max(largest, std::fabs(t));
  const double slack = 1e-12 * largest;
  if (v.lower_bound > claimed_bound + slack) {
    throw InputError(fmt::format(
        "{} is not within its recorded bound {:.6g} of a fixed point: one sweep changes it by "
        "{:.6g} (gamma = {}), so it is at least {:.6g} from theta*",
        what, claimed_bound, v.residual, gamma, v.lower_bound));
  }
  v.seconds = seconds_since(began);
  return v;
}

std::size_t table_sample_rows(std::size_t rows) noexcept {
  if (rows <= 20000) return rows;
  return std::max<std::size_t>(1000, rows / 100);
}

TableVerdict verify_table(const Problem& problem, const CompiledModel& model, std::size_t sample,
                          std::uint64_t seed, int threads) {
  const auto began = std::chrono::steady_clock::now();
  const std::size_t states = problem.partition.size(), actions = problem.actions.size();
  if (model.states() != states || model.actions() != actions) {
    throw InputError(fmt::format("the table has {} states x {} actions, the problem {} x {}",
                                 model.states(), model.actions(), states, actions));
  }
  TableVerdict out;
  out.rows = model.rows();
  CompileOptions co;
  co.threads = threads;
  for (const auto& run : state_runs(states, actions, sample, seed)) {
    // Not a structured binding: clang 14 (the fuzzing build's) cannot capture one in a lambda.
    const std::size_t first = run.first, end = run.second;
    const ModelSamples s = sample_model(problem, co, first, end);
    // A stochastic table's sub-rows are checked as rows, and its node probabilities too.
    const std::size_t k = s.samples;
    if (model.samples() != k) {
      throw InputError(fmt::format(
          "the table has {} disturbance nodes a row, the problem's model {}", model.samples(), k));
    }
    const auto check = [&](const auto& table) {
      // The samples' sub-rows are node-major over their own rows, the table's over all rows.
      const std::size_t sampled = s.states * actions, all = states * actions;
      for (std::size_t r = 0; r < s.rows(); ++r) {
        const std::size_t row = first * actions + r % sampled;
        const std::size_t at = s.node_of(r) * all + row;
        const std::string why = row_difference(table, s, r, at, problem.partition);
        if (!why.empty()) {
          throw InputError(fmt::format(
              "the table's row {} (state {}, action {}{}) is not the model's: {}", row,
              s.state_of(r), s.action_of(r),
              k > 1 ? fmt::format(", disturbance node {}", s.node_of(r)) : std::string(), why));
        }
      }
    };
    std::visit(
        [&](const auto& table) {
          if constexpr (std::is_same_v<std::decay_t<decltype(table)>, StochasticTable>) {
            for (std::size_t n = 0; n < k; ++n) {
              if (!same_bits(table.probability()[n], s.probability[n])) {
                throw InputError(fmt::format(
                    "the table's disturbance node {} has probability {}, the model's {}", n,
                    table.probability()[n], s.probability[n]));
              }
            }
            check(table.sub_rows());
          } else {
            check(table);
          }
        },
        model.table());
    out.rows_checked += s.rows();
  }
  out.seconds = seconds_since(began);
  return out;
}

}  // namespace fuzzyq
