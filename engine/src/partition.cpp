// SPDX-License-Identifier: MIT
#include "fuzzyq/partition.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fuzzyq {

TriangularPartition::TriangularPartition(std::vector<double> centers)
    : centers_(std::move(centers)) {
  if (centers_.size() < 2) {
    throw std::invalid_argument(
        fmt::format("a triangular partition needs at least 2 centers, got {}", centers_.size()));
  }
  for (std::size_t i = 0; i < centers_.size(); ++i) {
    if (!std::isfinite(centers_[i])) {
      throw std::invalid_argument(fmt::format("center {} is not finite ({})", i, centers_[i]));
    }
    if (i > 0 && !(centers_[i] > centers_[i - 1])) {
      throw std::invalid_argument(
          fmt::format("centers must be strictly increasing: center {} = {} follows center {} = {}",
                      i, centers_[i], i - 1, centers_[i - 1]));
    }
  }
}

TriangularPartition TriangularPartition::uniform(double lower, double upper, std::size_t n) {
  if (n < 2)
    throw std::invalid_argument(fmt::format("a uniform partition needs n >= 2, got {}", n));
  if (!(upper > lower)) {
    throw std::invalid_argument(
        fmt::format("a uniform partition needs lower < upper, got [{}, {}]", lower, upper));
  }
  std::vector<double> c(n);
  // Computed from both ends so that the outer centers are the bounds exactly.
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n - 1);
    c[i] = lower * (1.0 - t) + upper * t;
  }
  c.front() = lower;
  c.back() = upper;
  return TriangularPartition(std::move(c));
}

Bracket TriangularPartition::bracket(double x) const noexcept {
  const std::size_t last = centers_.size() - 1;
  if (!(x > centers_.front())) return {0, 0.0};  // also catches NaN: clamp to the first center
  if (x >= centers_[last]) return {last - 1, 1.0};
  // The first center strictly greater than x; x lies in [c_{k-1}, c_k).
  const auto it = std::upper_bound(centers_.begin(), centers_.end(), x);
  const std::size_t upper = static_cast<std::size_t>(it - centers_.begin());
  const std::size_t lower = upper - 1;
  const double w = (x - centers_[lower]) / (centers_[upper] - centers_[lower]);
  return {lower, w};
}

double TriangularPartition::degree(std::size_t i, double x) const {
  const Bracket b = bracket(x);
  if (i == b.lower) return 1.0 - b.upper_weight;
  if (i == b.lower + 1) return b.upper_weight;
  return 0.0;
}

}  // namespace fuzzyq
