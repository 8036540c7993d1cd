// SPDX-License-Identifier: MIT
#pragma once

// The theta that the sweep benchmarks start from: uniform in [0, 10) (the navigation reward's
// scale) from a fixed seed. Not a constant: with every theta equal, each row's best action and
// each comparison of old and new values come out the same, so bodies with branches on them run
// as if the branches were free. On a mid-solve theta of the 41 grid the session-2 row body took
// 21 ns per row where this benchmark, on a constant theta, had measured 15 (docs/PERFORMANCE.md).
#include <cstddef>
#include <random>

#include "aligned_vector.hpp"

namespace fuzzyq::bench {

inline AlignedVector random_theta(std::size_t rows) {
  AlignedVector theta(rows);
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> value(0.0, 10.0);
  for (double& t : theta) t = value(rng);
  return theta;
}

}  // namespace fuzzyq::bench
