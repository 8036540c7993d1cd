// SPDX-License-Identifier: MIT
#include "fuzzyq/partition.hpp"
#include "fuzzyq/product_partition.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fuzzyq {

namespace {
void check_centers(const std::vector<double>& c) {
  if (c.size() < 2) {
    throw std::invalid_argument(
        fmt::format("a triangular partition needs at least 2 centers, got {}", c.size()));
  }
  if (c.size() > kMaxCentersPerDimension) {
    throw std::invalid_argument(fmt::format("{} centers: more than the {} one dimension may have",
                                            c.size(), kMaxCentersPerDimension));
  }
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!std::isfinite(c[i])) {
      throw std::invalid_argument(fmt::format("center {} is not finite ({})", i, c[i]));
    }
    if (i > 0 && !(c[i] > c[i - 1])) {
      throw std::invalid_argument(
          fmt::format("centers must be strictly increasing: center {} = {} follows center {} = {}",
                      i, c[i], i - 1, c[i - 1]));
    }
  }
}
}  // namespace

TriangularPartition::TriangularPartition(std::vector<double> centers)
    : centers_(std::move(centers)) {
  check_centers(centers_);
}

TriangularPartition TriangularPartition::periodic(std::vector<double> centers, double period) {
  TriangularPartition p(std::move(centers));
  const auto& c = p.centers_;
  if (!(period > 0.0) || !std::isfinite(period)) {
    throw std::invalid_argument(
        fmt::format("a periodic partition needs a positive, finite period, got {}", period));
  }
  if (!(c.back() < c.front() + period)) {
    throw std::invalid_argument(fmt::format(
        "periodic partition of period {}: the last center {} must lie below the first plus one "
        "period ({}); the seam is one center, so do not list {} a second time",
        period, c.back(), c.front() + period, c.front() + period));
  }
  p.period_ = period;
  return p;
}

TriangularPartition TriangularPartition::uniform(double lower, double upper, std::size_t n) {
  return TriangularPartition(linspace(lower, upper, n));
}

Bracket TriangularPartition::bracket(double x) const noexcept {
  const std::size_t last = centers_.size() - 1;
  if (std::isnan(x)) return {0, 1, 0.0};
  if (period_ > 0.0) {
    // Wrap into [c_0, c_0 + P) as MATLAB's mod does (x - floor(x / P) P); rounding can land on
    // c_0 + P itself, which is c_0.
    // Points inside one period are left as they are, so that the centers stay exact.
    const double c0 = centers_.front();
    double y = x;
    if (!(x >= c0 && x < c0 + period_)) {
      const double shifted = x - c0;
      y = c0 + (shifted - std::floor(shifted / period_) * period_);
      if (!(y < c0 + period_) || !(y >= c0)) y = c0;
    }
    if (y >= centers_[last]) {
      const double w = (y - centers_[last]) / (c0 + period_ - centers_[last]);
      return {last, 0, std::min(w, 1.0)};
    }
    x = y;
  }
  if (!(x > centers_.front())) return {0, 1, 0.0};  // clamp to the first center
  if (x >= centers_[last]) return {last - 1, last, 1.0};
  // The first center strictly greater than x; x lies in [c_{k-1}, c_k).
  const auto it = std::upper_bound(centers_.begin(), centers_.end(), x);
  const std::size_t upper = static_cast<std::size_t>(it - centers_.begin());
  const std::size_t lower = upper - 1;
  const double w = (x - centers_[lower]) / (centers_[upper] - centers_[lower]);
  return {lower, upper, w};
}

double TriangularPartition::degree(std::size_t i, double x) const {
  const Bracket b = bracket(x);
  double d = 0.0;
  if (i == b.lower) d += 1.0 - b.upper_weight;
  if (i == b.upper) d += b.upper_weight;
  return d;
}

std::vector<double> linspace(double a, double b, std::size_t n) {
  if (n < 2) throw std::invalid_argument(fmt::format("linspace needs n >= 2, got {}", n));
  // Before allocating (fuzz_problem_file found `linspace = 2222222222222221` ending in
  // std::bad_alloc).
  if (n > kMaxCentersPerDimension) {
    throw std::invalid_argument(
        fmt::format("linspace of {} centers: more than the {} one dimension may have", n,
                    kMaxCentersPerDimension));
  }
  if (!std::isfinite(a) || !std::isfinite(b) || !(b > a)) {
    throw std::invalid_argument(
        fmt::format("linspace needs finite a < b, got a = {}, b = {}", a, b));
  }
  std::vector<double> v(n);
  const double d = (b - a) / static_cast<double>(n - 1);
  v.front() = a;
  v.back() = b;
  const std::size_t half = n / 2;
  for (std::size_t i = 1; i < half; ++i) {
    v[i] = a + static_cast<double>(i) * d;
    v[n - 1 - i] = b - static_cast<double>(i) * d;
  }
  if (n % 2 == 1 && n > 1) v[half] = a == -b ? 0.0 : (a + b) / 2.0;
  return v;
}

std::vector<double> symmetric_log_grid(std::size_t n, double bound, double start_power,
                                       double end_power) {
  if (n < 3 || n % 2 == 0 || n > ProductPartition::kMaxStates) {
    throw std::invalid_argument(fmt::format(
        "a symmetric logarithmic grid needs an odd number of centers from 3 to {}, got {}",
        ProductPartition::kMaxStates, n));
  }
  if (!(bound > 0.0) || !std::isfinite(bound)) {
    throw std::invalid_argument(
        fmt::format("a symmetric logarithmic grid needs a positive bound, got {}", bound));
  }
  const std::vector<double> powers = linspace(start_power, end_power, (n + 1) / 2);
  const double lo = std::pow(10.0, start_power), hi = std::pow(10.0, end_power);
  std::vector<double> v(n);
  const std::size_t mid = n / 2;
  for (std::size_t i = 0; i < powers.size(); ++i) {
    const double s = bound * ((std::pow(10.0, powers[i]) - lo) / (hi - lo));
    v[mid + i] = s;
    v[mid - i] = -s;
  }
  v[mid] = 0.0;
  return v;
}

}  // namespace fuzzyq
