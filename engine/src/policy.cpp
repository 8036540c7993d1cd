// SPDX-License-Identifier: MIT
#include "fuzzyq/policy.hpp"

#include <fmt/format.h>
#include <stdexcept>

#include "fuzzyq/kernels/greedy_actions.hpp"
#include "membership_buffer.hpp"

namespace fuzzyq {

namespace {
void check_theta_size(const Problem& p, std::size_t size) {
  const std::size_t want = p.partition.size() * p.actions.size();
  if (size != want) {
    throw std::invalid_argument(
        fmt::format("theta has {} entries but problem '{}' needs {} states x {} actions = {}", size,
                    p.name, p.partition.size(), p.actions.size(), want));
  }
}
}  // namespace

std::vector<std::int32_t> center_actions(const Problem& problem, std::span<const double> theta) {
  check_theta_size(problem, theta.size());
  std::vector<std::int32_t> best(problem.partition.size());
  kernels::greedy_actions(theta, problem.actions.size(), best);
  return best;
}

GreedyPolicy::GreedyPolicy(const Problem& problem, std::vector<double> theta)
    : problem_(problem), theta_(std::move(theta)) {
  check_theta_size(problem_, theta_.size());
}

std::size_t GreedyPolicy::action_index(std::span<const double> x) const {
  const std::size_t m = problem_.actions.size();
  detail::MembershipBuffer mu(problem_.partition);
  const std::size_t n = mu.evaluate(x);
  std::size_t best = 0;
  double best_q = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    double q = 0.0;
    for (std::size_t k = 0; k < n; ++k) q += mu.degree[k] * theta_[mu.index[k] * m + j];
    if (j == 0 || q > best_q) {
      best = j;
      best_q = q;
    }
  }
  return best;
}

void GreedyPolicy::act(std::span<const double> x, std::span<double> u) const {
  problem_.actions.action(action_index(x), u);
}

InterpolatedPolicy::InterpolatedPolicy(const Problem& problem, std::span<const double> theta)
    : problem_(problem), best_(center_actions(problem, theta)) {}

void InterpolatedPolicy::act(std::span<const double> x, std::span<double> u) const {
  detail::MembershipBuffer mu(problem_.partition);
  const std::size_t n = mu.evaluate(x);
  std::vector<double> uj(u.size());
  for (double& v : u) v = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    problem_.actions.action(static_cast<std::size_t>(best_[mu.index[k]]), uj);
    for (std::size_t a = 0; a < u.size(); ++a) u[a] += mu.degree[k] * uj[a];
  }
}

}  // namespace fuzzyq
