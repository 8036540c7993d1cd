// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace fuzzyq {

// Where a point falls in a 1-D triangular partition: between the centers `lower` and `upper`, with
// degree 1 - upper_weight in the lower set and upper_weight in the upper one. upper is lower + 1,
// except in the seam cell of a periodic partition, where it is 0 (the first center again).
struct Bracket {
  std::size_t lower;
  std::size_t upper;
  double upper_weight;
};

// A 1-D triangular fuzzy partition (the paper's Fig. 1, left). Set i peaks at center c_i with
// degree 1 and falls linearly to 0 at its neighbours' centers, so the degrees of any point sum to 1
// and each set is normal: Assumptions 1 and 2 hold by construction, whatever the centers.
//
// Two kinds of ends:
// - clamped (the default): points beyond the outer centers are clamped to them;
// - periodic, of period P: the dimension is a circle [c_0, c_0 + P), for an angle. The last cell
//   runs from c_{n-1} to c_0 + P, where the first set peaks again: the seam is one center, not two
//   (an angle of -pi and one of +pi are the same point and have the same degrees). Every point is
//   first wrapped into [c_0, c_0 + P).
// The most centers one dimension may have: 2^24 (128 MiB of centers), far beyond any grid that
// solves (a 2-D grid of them is past a partition's 2^31 states). Every entrance (linspace, a list
// of centers, a problem file, --grid, a study's reference) is held to it before it allocates.
inline constexpr std::size_t kMaxCentersPerDimension = std::size_t{1} << 24;

class TriangularPartition {
 public:
  // Centers must be finite, strictly increasing, and at least 2; otherwise std::invalid_argument
  // names the offending value and its position.
  explicit TriangularPartition(std::vector<double> centers);

  // The periodic partition of period `period` over these centers: as above, and besides the last
  // center must lie below c_0 + period (a center at c_0 + period would be c_0 a second time).
  static TriangularPartition periodic(std::vector<double> centers, double period);

  // n centers evenly spaced over [lower, upper], n >= 2, as linspace() builds them.
  static TriangularPartition uniform(double lower, double upper, std::size_t n);

  [[nodiscard]] std::size_t size() const noexcept { return centers_.size(); }
  [[nodiscard]] const std::vector<double>& centers() const noexcept { return centers_; }
  [[nodiscard]] double center(std::size_t i) const { return centers_[i]; }
  [[nodiscard]] bool is_periodic() const noexcept { return period_ > 0.0; }
  // The period of a periodic partition; 0 for a clamped one.
  [[nodiscard]] double period() const noexcept { return period_; }

  // The bracketing interval of x in O(log n); the degree of every set outside it is 0. NaN falls on
  // the first center.
  [[nodiscard]] Bracket bracket(double x) const noexcept;

  // mu_i(x), for tests and plots; the solver path uses bracket().
  [[nodiscard]] double degree(std::size_t i, double x) const;

 private:
  std::vector<double> centers_;
  double period_ = 0.0;
};

// n values from a to b as MATLAB's and Octave's linspace computes them, symmetric from both ends:
// with d = (b - a) / (n - 1), value i is a + i d in the first half and b - (n - 1 - i) d in the
// second; for odd n the middle one is (a + b) / 2, exactly 0 when a = -b. So grids written for the
// toolbox (ApproxRL) give the same centers to the bit. n >= 2, a < b, both finite.
[[nodiscard]] std::vector<double> linspace(double a, double b, std::size_t n);

// The toolbox's symmetric logarithmic grid (symloggrid): n (odd) centers on [-bound, bound], dense
// near 0. The n_half = (n + 1) / 2 non-negative centers are bound * (10^p_i - 10^sp) / (10^ep -
// 10^sp) for p = linspace(sp, ep, n_half), mirrored for the negative half. bound > 0, sp < ep.
[[nodiscard]] std::vector<double> symmetric_log_grid(std::size_t n, double bound,
                                                     double start_power = 0.0,
                                                     double end_power = 1.0);

}  // namespace fuzzyq
