// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace fuzzyq {

// Where a point falls in a 1-D triangular partition: between centers lower and lower + 1, with
// degree 1 - upper_weight in the lower set and upper_weight in the upper one.
struct Bracket {
  std::size_t lower;
  double upper_weight;
};

// A 1-D triangular fuzzy partition (the paper's Fig. 1, left). Set i peaks at center c_i with
// degree 1 and falls linearly to 0 at its neighbours' centers, so the degrees of any point sum to 1
// and each set is normal: Assumptions 1 and 2 hold by construction, whatever the centers. Points
// beyond the outer centers are clamped to them.
class TriangularPartition {
 public:
  // Centers must be finite, strictly increasing, and at least 2; otherwise std::invalid_argument
  // names the offending value and its position.
  explicit TriangularPartition(std::vector<double> centers);

  // n centers evenly spaced over [lower, upper], n >= 2.
  static TriangularPartition uniform(double lower, double upper, std::size_t n);

  [[nodiscard]] std::size_t size() const noexcept { return centers_.size(); }
  [[nodiscard]] const std::vector<double>& centers() const noexcept { return centers_; }
  [[nodiscard]] double center(std::size_t i) const { return centers_[i]; }

  // The bracketing interval of x in O(log n); the degree of every set outside it is 0.
  [[nodiscard]] Bracket bracket(double x) const noexcept;

  // mu_i(x), for tests and plots; the solver path uses bracket().
  [[nodiscard]] double degree(std::size_t i, double x) const;

 private:
  std::vector<double> centers_;
};

}  // namespace fuzzyq
