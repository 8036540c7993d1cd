// SPDX-License-Identifier: MIT
// Block Gauss-Seidel, the parallel serial variant: against its reference twin, deterministic for a
// number of blocks whatever runs it, the serial sweep at 1 block and Jacobi across states at one
// block per state, and between Jacobi and theta* from theta_0 = 0 (Proposition 3's sandwich).
#include <tbb/task_arena.h>
#include <catch2/catch.hpp>
#include <random>
#include <type_traits>
#include <vector>

#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "random_problem.hpp"
#include "split9_copy.hpp"

using fuzzyq::Variant;
using fuzzyq::kernels::RowRule;
using fuzzyq::test::max_abs_diff;
using fuzzyq::test::random_vector;

namespace {

template <class View>
void check_blocks(const View& view, std::size_t actions, std::size_t states,
                  const std::vector<double>& theta) {
  for (RowRule rule : {RowRule::paper, RowRule::self}) {
    for (std::size_t blocks : {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{7}}) {
      if (blocks > states) continue;
      std::vector<double> want(theta.size());
      const double want_change = fuzzyq::kernels::block_gauss_seidel_sweep_reference(
          view, actions, 0.95, theta, want, blocks, rule);
      for (int threads : {1, 2, 4}) {
        std::vector<double> got(theta.size(), -1.0);
        const double change = tbb::task_arena(threads).execute([&] {
          if constexpr (std::is_same_v<View, fuzzyq::kernels::StencilView>) {
            return fuzzyq::kernels::block_gauss_seidel_sweep(
                view, actions, 0.95, theta, got, blocks, fuzzyq::kernels::ThetaLayout::row_major,
                rule);
          } else {
            return fuzzyq::kernels::block_gauss_seidel_sweep(view, actions, 0.95, theta, got,
                                                             blocks, rule);
          }
        });
        CHECK(got == want);
        CHECK(change == want_change);
      }
    }
  }
}

std::vector<double> block_map(const fuzzyq::TransitionTable& t, double gamma,
                              const std::vector<double>& theta, std::size_t blocks) {
  std::vector<double> out(theta.size());
  fuzzyq::kernels::block_gauss_seidel_sweep_reference(t.view(), t.actions(), gamma, theta, out,
                                                      blocks);
  return out;
}

}  // namespace

TEST_CASE("block Gauss-Seidel equals its reference bitwise for any thread count",
          "[kernel][block]") {
  std::mt19937_64 rng(80);
  for (std::size_t actions : {1, 3, 9, 25}) {
    const auto t = fuzzyq::test::random_table(rng, {60, actions, 8, 10.0, 0.0, 0.1});
    const auto theta = random_vector(rng, t.rows(), -20, 20);
    check_blocks(t.view(), actions, t.states(), theta);
    std::vector<float> w(t.weight().begin(), t.weight().end());
    const fuzzyq::TransitionTableFloat tf(t.states(), actions, t.row_ptr(), t.col(), w, t.reward(),
                                          t.terminal());
    check_blocks(tf.view(), actions, tf.states(), theta);
  }
  for (std::size_t dims : {1, 2, 4}) {
    const auto s = fuzzyq::test::random_stencil(rng, dims, 9, 0.1, 5, dims == 2);
    check_blocks(s.view(), 9, s.states(), random_vector(rng, s.rows(), -20, 20));
  }
}

TEST_CASE(
    "block Gauss-Seidel over split9 matches its reference to rounding, any thread count, "
    "any visit order",
    "[kernel][block][stencil]") {
  std::mt19937_64 rng(83);
  using fuzzyq::kernels::ThetaLayout;
  for (std::size_t dims : {3, 4, 5}) {
    const auto s = fuzzyq::test::random_stencil(rng, dims, 9, dims == 4 ? 0.1 : 0.0, 4);
    if (!fuzzyq::test::split9_sweeps(s.view(), 9)) return;
    const auto theta = random_vector(rng, s.rows(), -20, 20);
    const double scale = fuzzyq::test::max_abs(theta);
    std::vector<double> split(s.rows());
    fuzzyq::kernels::to_theta_layout(ThetaLayout::split9, 9, theta, split);
    for (RowRule rule : {RowRule::paper, RowRule::self}) {
      for (std::size_t blocks : {1, 2, 5}) {
        // In index order, and in a random visit order (SerialOrder::value's kind).
        for (const auto& order : {std::vector<std::int32_t>{},
                                  fuzzyq::test::random_block_order(rng, s.states(), blocks)}) {
          std::vector<double> want(s.rows());
          fuzzyq::kernels::block_gauss_seidel_sweep_reference(s.view(), 9, 0.95, theta, want,
                                                              blocks, rule, order);
          std::vector<double> first;
          for (int threads : {1, 2, 4}) {
            std::vector<double> next(s.rows()), back(s.rows());
            tbb::task_arena(threads).execute([&] {
              fuzzyq::kernels::block_gauss_seidel_sweep(s.view(), 9, 0.95, split, next, blocks,
                                                        ThetaLayout::split9, rule, order);
            });
            fuzzyq::kernels::from_theta_layout(ThetaLayout::split9, 9, next, back);
            for (std::size_t r = 0; r < s.rows(); ++r)
              REQUIRE(back[r] == Approx(want[r]).margin(1e-10 * scale));
            if (first.empty()) first = back;
            CHECK(back == first);
          }
          // One block is the serial sweep in the same order, bitwise.
          if (blocks == 1) {
            std::vector<double> next(s.rows());
            fuzzyq::kernels::block_gauss_seidel_sweep(s.view(), 9, 0.95, split, next, 1,
                                                      ThetaLayout::split9, rule, order);
            auto serial = split;
            fuzzyq::kernels::gauss_seidel_sweep(s.view(), 9, 0.95, serial, ThetaLayout::split9,
                                                {order, {}}, rule);
            CHECK(next == serial);
          }
        }
      }
    }
  }
}

TEST_CASE("one block is the serial sweep, one block per state Jacobi across states",
          "[kernel][block]") {
  std::mt19937_64 rng(81);
  const auto t = fuzzyq::test::random_table(rng, {40, 5, 6});
  const auto theta = random_vector(rng, t.rows(), -20, 20);
  for (RowRule rule : {RowRule::paper, RowRule::self}) {
    std::vector<double> one(t.rows()), all(t.rows()), jacobi(t.rows());
    auto serial = theta;
    fuzzyq::kernels::block_gauss_seidel_sweep(t.view(), 5, 0.9, theta, one, 1, rule);
    fuzzyq::kernels::gauss_seidel_sweep(t.view(), 5, 0.9, serial, {}, rule);
    CHECK(one == serial);
    // One block per state is Jacobi across states, but in place among a state's own rows: equal
    // to the Jacobi sweep where no row has its own state among its corners.
    fuzzyq::kernels::block_gauss_seidel_sweep(t.view(), 5, 0.9, theta, all, t.states(), rule);
    fuzzyq::kernels::jacobi_sweep(t.view(), 5, 0.9, theta, jacobi, rule);
    for (std::size_t r = 0; r < t.rows(); ++r) {
      bool own = false;
      for (std::uint64_t k = t.row_ptr()[r]; k < t.row_ptr()[r + 1]; ++k)
        own = own || static_cast<std::size_t>(t.col()[k]) == r / 5;
      if (!own) CHECK(all[r] == jacobi[r]);
    }
  }
  std::vector<double> next(t.rows());
  CHECK_THROWS(fuzzyq::kernels::block_gauss_seidel_sweep(t.view(), 5, 0.9, theta, next, 0));
}

TEST_CASE("from theta_0 = 0 block Gauss-Seidel stays between Jacobi and theta* (Proposition 3)",
          "[theory][block]") {
  std::mt19937_64 rng(82);
  for (int trial = 0; trial < 100; ++trial) {
    fuzzyq::test::RandomTableSpec spec;
    spec.states = 10 + static_cast<std::size_t>(trial % 5) * 10;
    spec.actions = 1 + static_cast<std::size_t>(trial % 4);
    spec.max_entries = 1 + static_cast<std::size_t>(trial % 8);
    const auto t = fuzzyq::test::random_table(rng, spec);  // rewards >= 0
    const double gamma = 0.9;
    const auto star = fuzzyq::solve(t, Variant::parallel, {gamma, 1e-13, 100000, 1}).theta;
    const std::size_t blocks = 2 + static_cast<std::size_t>(trial % 3);
    std::vector<double> jac(t.rows(), 0.0), blk(t.rows(), 0.0), next(t.rows());
    for (int k = 0; k < 30; ++k) {
      fuzzyq::kernels::jacobi_sweep_reference(t.view(), t.actions(), gamma, jac, next);
      jac = next;
      blk = block_map(t, gamma, blk, blocks);
      for (std::size_t i = 0; i < jac.size(); ++i) {
        REQUIRE(jac[i] <= blk[i] + 1e-12);
        REQUIRE(blk[i] <= star[i] + 1e-9);
      }
    }
  }
}

TEST_CASE("block Gauss-Seidel solves to the paper's fixed point, the same on any thread count",
          "[regression][block]") {
  const auto m = fuzzyq::compile_model(fuzzyq::navigation_uniform_problem());
  const fuzzyq::SolverOptions two{0.98, 0.01, 1000, 2};
  const auto par = fuzzyq::solve(m, Variant::parallel, two);
  for (Variant v : {Variant::block_gs, Variant::block_gs_self}) {
    const auto b = fuzzyq::solve(m, v, two);
    CHECK(b.threads == 2);
    CHECK(b.iterations <= par.iterations);
    CHECK(max_abs_diff(b.theta, par.theta) <= b.error_bound() + par.error_bound());
    // Two blocks in an arena of any size: the same bits.
    const auto again = tbb::task_arena(1).execute([&] { return fuzzyq::solve(m, v, two); });
    CHECK(again.theta == b.theta);
  }
  fuzzyq::SolverOptions matlab = two;
  matlab.serial_order = fuzzyq::SerialOrder::matlab;
  CHECK_THROWS_WITH(fuzzyq::solve(m, Variant::block_gs, matlab),
                    Catch::Matchers::Contains("not matlab"));
}
