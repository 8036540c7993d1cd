// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "fuzzyq/problem.hpp"

namespace fuzzyq {

// A state-feedback policy u = h(x). Both policies below keep a reference to their Problem, which
// must outlive them, and are safe to call from many threads at once.
class Policy {
 public:
  virtual ~Policy() = default;
  // Writes h(x) into u (size problem.actions.dims()).
  virtual void act(std::span<const double> x, std::span<double> u) const = 0;
};

// The crisp greedy policy h(x) = argmax_j sum_i mu_i(x) theta_ij (eq. 3 applied to F(theta)),
// ties going to the lowest action index.
class GreedyPolicy final : public Policy {
 public:
  // theta is states x actions, row-major; throws std::invalid_argument when its size is wrong.
  GreedyPolicy(const Problem& problem, std::vector<double> theta);
  [[nodiscard]] std::size_t action_index(std::span<const double> x) const;
  void act(std::span<const double> x, std::span<double> u) const override;

 private:
  const Problem& problem_;
  std::vector<double> theta_;
};

// The paper's interpolated policy (section 6.1): h(x) = sum_i mu_i(x) u_{j*_i}, with j*_i the best
// action at center i. It equals the crisp policy at the centers and is continuous between them.
class InterpolatedPolicy final : public Policy {
 public:
  InterpolatedPolicy(const Problem& problem, std::span<const double> theta);
  void act(std::span<const double> x, std::span<double> u) const override;
  [[nodiscard]] const std::vector<std::int32_t>& best_actions() const noexcept { return best_; }

 private:
  const Problem& problem_;
  std::vector<std::int32_t> best_;
};

// j*_i for every center: the greedy action index at each center (parallel).
[[nodiscard]] std::vector<std::int32_t> center_actions(const Problem& problem,
                                                       std::span<const double> theta);

}  // namespace fuzzyq
