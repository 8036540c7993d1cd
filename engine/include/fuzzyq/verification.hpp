// SPDX-License-Identifier: MIT
#pragma once

// What a loaded answer claims, recomputed rather than believed (a checksum only stops accidents:
// FNV-1a is documented, so an edited file can be re-signed).
//
// A theta's claim is its error bound b >= ||theta - theta*||_inf. One Jacobi sweep of the paper's
// mapping T gives the residual r = ||T theta - theta||_inf, and since T is a gamma-contraction
// with fixed point theta* (the fixed point of every variant),
//   r / (1 + gamma) <= ||theta - theta*||_inf <= r / (1 - gamma).
// So r / (1 - gamma) is a bound certified by this sweep alone, and r / (1 + gamma) > b proves the
// claim false: such a theta (or a gamma edited in its record) is refused.
//
// A table's claim is that its rows are the model's: rows recompiled from the model (every row, or a
// sample of them) must equal the table's bitwise.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/problem.hpp"

namespace fuzzyq {

struct ThetaVerdict {
  double residual = 0.0;         // ||T theta - theta||_inf, one Jacobi sweep
  double claimed_bound = 0.0;    // the record's bound on ||theta - theta*||_inf
  double lower_bound = 0.0;      // residual / (1 + gamma): ||theta - theta*||_inf is at least this
  double certified_bound = 0.0;  // residual / (1 - gamma): and at most this
  double seconds = 0.0;
};

// The residual of `theta` under `model` and `gamma`, and the bounds it gives. fuzzyq::InputError,
// naming `what` (the file or variant), the residual and the claim, when the lower bound exceeds
// `claimed_bound` beyond rounding (1e-12 of max(1, max |theta|)).
[[nodiscard]] ThetaVerdict verify_theta(const CompiledModel& model, std::span<const double> theta,
                                        double gamma, double claimed_bound, const std::string& what,
                                        int threads = 0);

struct TableVerdict {
  std::size_t rows_checked = 0;
  std::size_t rows = 0;
  double seconds = 0.0;
};

// Rows of `model` recompiled from `problem`'s model and compared bitwise (reward, terminal flag,
// and the next state's memberships as the table's layout holds them): every row when `sample` is 0
// or at least the table's rows, else about `sample` rows in 64 runs of consecutive states at
// positions drawn from `seed`. fuzzyq::InputError names the first row that differs, its state,
// action and what differs.
[[nodiscard]] TableVerdict verify_table(const Problem& problem, const CompiledModel& model,
                                        std::size_t sample, std::uint64_t seed, int threads = 0);

// The sample a loaded table is checked on: 1,000 rows or 1% of them, whichever is larger (every
// row of a table of at most 20,000).
[[nodiscard]] std::size_t table_sample_rows(std::size_t rows) noexcept;

}  // namespace fuzzyq
