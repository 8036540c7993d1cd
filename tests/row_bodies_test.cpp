// SPDX-License-Identifier: MIT
// Every row body the kernels build, against the reference twins, bitwise: the chunked body for any
// action count (its chunks of 8, 4, 2 and 1), the bodies for 2, 3 and 5 actions (CSR tables and
// stencils of 1 or 2 dimensions), the Jacobi sweep's groups of 4 or 8 rows for 2 to 5 actions
// (groups with a terminal or seam row and a block's last rows taking the one-row body), the
// 9-action body, each in 1 to 8 dimensions, both rules, with
// terminal rows and periodic seams; Jacobi on 1, 2 and 4 threads, Gauss-Seidel, and block
// Gauss-Seidel on 1, 2 and 3 blocks.
#include <tbb/task_arena.h>
#include <catch2/catch.hpp>
#include <random>
#include <type_traits>
#include <vector>

#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "random_problem.hpp"

using fuzzyq::kernels::RowRule;
using fuzzyq::test::random_stencil;
using fuzzyq::test::random_vector;

namespace {

template <class View>
void check_all_sweeps(const View& view, std::size_t actions, RowRule rule,
                      const std::vector<double>& theta) {
  const double gamma = 0.93;
  std::vector<double> want(theta.size());
  const double want_change =
      fuzzyq::kernels::jacobi_sweep_reference(view, actions, gamma, theta, want, rule);
  for (int threads : {1, 2, 4}) {
    std::vector<double> got(theta.size());
    const double change = tbb::task_arena(threads).execute([&] {
      if constexpr (std::is_same_v<View, fuzzyq::kernels::StencilView>) {
        return fuzzyq::kernels::jacobi_sweep(view, actions, gamma, theta, got,
                                             fuzzyq::kernels::ThetaLayout::row_major, rule);
      } else {
        return fuzzyq::kernels::jacobi_sweep(view, actions, gamma, theta, got, rule);
      }
    });
    REQUIRE(got == want);
    REQUIRE(change == want_change);
  }
  auto a = theta, b = theta;
  double ca = 0.0;
  if constexpr (std::is_same_v<View, fuzzyq::kernels::StencilView>) {
    ca = fuzzyq::kernels::gauss_seidel_sweep(view, actions, gamma, a,
                                             fuzzyq::kernels::ThetaLayout::row_major, {}, rule);
  } else {
    ca = fuzzyq::kernels::gauss_seidel_sweep(view, actions, gamma, a, {}, rule);
  }
  REQUIRE(ca == fuzzyq::kernels::gauss_seidel_sweep_reference(view, actions, gamma, b, {}, rule));
  REQUIRE(a == b);
  for (std::size_t blocks : {1, 2, 3}) {
    if (blocks > theta.size() / actions) break;  // at most one block per state
    std::vector<double> x(theta.size()), y(theta.size());
    const double cx = tbb::task_arena(2).execute([&] {
      if constexpr (std::is_same_v<View, fuzzyq::kernels::StencilView>) {
        return fuzzyq::kernels::block_gauss_seidel_sweep(
            view, actions, gamma, theta, x, blocks, fuzzyq::kernels::ThetaLayout::row_major, rule);
      } else {
        return fuzzyq::kernels::block_gauss_seidel_sweep(view, actions, gamma, theta, x, blocks,
                                                         rule);
      }
    });
    const double cy = fuzzyq::kernels::block_gauss_seidel_sweep_reference(view, actions, gamma,
                                                                          theta, y, blocks, rule);
    REQUIRE(x == y);
    REQUIRE(cx == cy);
  }
}

// Action counts that take every path: each specialised count, and the chunked body with every
// mix of chunks (1, 4 + 2 + 1, 8, 8 + 4 + 1, 16, 16 + 1, 8 + 8 + 8 + 1).
const std::vector<std::size_t> kActions = {1, 2, 3, 4, 5, 7, 8, 9, 13, 16, 17, 25};
// Above 2 dimensions: the grouped Jacobi body's counts (2 to 5), the 9-action body and the chunked
// one, where 15 = 8 + 4 + 2 + 1 runs every chunk (the reference's 2^d corners make more counts
// slow to check).
const std::vector<std::size_t> kActionsMidDims = {1, 2, 3, 4, 5, 9, 15, 25};
const std::vector<std::size_t> kActionsHighDims = {2, 3, 5, 9, 15};

}  // namespace

TEST_CASE("every stencil row body equals the reference bitwise: 1 to 8 dimensions, any count",
          "[kernel][stencil][bodies]") {
  std::mt19937_64 rng(181);
  for (RowRule rule : {RowRule::paper, RowRule::self}) {
    for (std::size_t dims = 1; dims <= 8; ++dims) {
      for (std::size_t actions : dims <= 2   ? kActions
                                 : dims <= 4 ? kActionsMidDims
                                             : kActionsHighDims) {
        for (bool periodic : {false, true}) {
          INFO("dims " << dims << ", actions " << actions << ", periodic " << periodic
                       << ", self rule " << (rule == RowRule::self));
          // Up to 5 points per dimension below 5-D, 2 to 3 above.
          const auto s = random_stencil(rng, dims, actions, 0.1, dims <= 4 ? 5 : 3, periodic);
          check_all_sweeps(s.view(), actions, rule, random_vector(rng, s.rows(), -20, 20));
        }
      }
    }
  }
}

TEST_CASE("every CSR row body equals the reference bitwise, double and float weights, any count",
          "[kernel][bodies]") {
  std::mt19937_64 rng(182);
  for (RowRule rule : {RowRule::paper, RowRule::self}) {
    for (std::size_t actions : kActions) {
      INFO("actions " << actions << ", self rule " << (rule == RowRule::self));
      const auto dbl = fuzzyq::test::random_table(rng, {600, actions, 12, 10.0, -2.0, 0.1});
      check_all_sweeps(dbl.view(), actions, rule, random_vector(rng, dbl.rows(), -20, 20));
      std::vector<float> w(dbl.weight().begin(), dbl.weight().end());
      const fuzzyq::TransitionTableFloat f(dbl.states(), actions, dbl.row_ptr(), dbl.col(), w,
                                           dbl.reward(), dbl.terminal());
      check_all_sweeps(f.view(), actions, rule, random_vector(rng, f.rows(), -20, 20));
    }
  }
}
