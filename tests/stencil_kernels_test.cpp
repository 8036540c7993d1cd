// SPDX-License-Identifier: MIT
// The stencil and float-CSR sweeps against their reference twins, and the split9 theta layout.
#include <tbb/task_arena.h>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"
#include "random_problem.hpp"
#include "split9_copy.hpp"

using fuzzyq::kernels::ThetaLayout;
using fuzzyq::test::random_stencil;
using fuzzyq::test::random_vector;

namespace {
// Both sweeps of a table against their reference twins, bitwise: Jacobi on 1, 2 and 4 threads
// (values and change), Gauss-Seidel in index order.
template <class View>
void check_bitwise_against_reference(const View& view, std::size_t actions, double gamma,
                                     const std::vector<double>& theta) {
  std::vector<double> want(theta.size());
  const double want_change =
      fuzzyq::kernels::jacobi_sweep_reference(view, actions, gamma, theta, want);
  for (int threads : {1, 2, 4}) {
    std::vector<double> got(theta.size());
    const double change = tbb::task_arena(threads).execute(
        [&] { return fuzzyq::kernels::jacobi_sweep(view, actions, gamma, theta, got); });
    CHECK(got == want);
    CHECK(change == want_change);
  }
  auto a = theta, b = theta;
  CHECK(fuzzyq::kernels::gauss_seidel_sweep(view, actions, gamma, a) ==
        fuzzyq::kernels::gauss_seidel_sweep_reference(view, actions, gamma, b));
  CHECK(a == b);
}
}  // namespace

TEST_CASE("float-weight CSR sweeps equal their reference bitwise on 1, 2 and 4 threads",
          "[kernel]") {
  std::mt19937_64 rng(50);
  for (std::size_t actions : {1, 9, 70}) {
    const auto dbl = fuzzyq::test::random_table(rng, {2000, actions, 16, 10.0, 0.0, 0.05});
    std::vector<float> w(dbl.weight().begin(), dbl.weight().end());
    const fuzzyq::TransitionTableFloat t(dbl.states(), actions, dbl.row_ptr(), dbl.col(), w,
                                         dbl.reward(), dbl.terminal());
    check_bitwise_against_reference(t.view(), actions, 0.9, random_vector(rng, t.rows(), -20, 20));
  }
}

TEST_CASE("row-major stencil sweeps equal their reference bitwise", "[kernel][stencil]") {
  std::mt19937_64 rng(51);
  for (std::size_t dims = 1; dims <= 6; ++dims) {
    for (std::size_t actions : {1, 9, 4}) {
      const auto s = random_stencil(rng, dims, actions, dims % 2 ? 0.1 : 0.0);
      check_bitwise_against_reference(s.view(), actions, 0.95,
                                      random_vector(rng, s.rows(), -20, 20));
    }
  }
}

TEST_CASE("a stencil sweep refuses a dimension no body has room for", "[kernel][stencil]") {
  std::mt19937_64 rng(59);
  const auto s = random_stencil(rng, 2, 3, 0.0);
  const std::vector<double> theta = random_vector(rng, s.rows(), -20, 20);
  std::vector<double> next(theta.size());
  for (std::size_t dims : {std::size_t{0}, fuzzyq::kernels::kMaxStencilDims + 1}) {
    fuzzyq::kernels::StencilView view = s.view();
    view.dims = dims;
    CHECK_THROWS_WITH(fuzzyq::kernels::jacobi_sweep(view, 3, 0.9, theta, next),
                      Catch::Contains(std::to_string(dims) + " dimensions"));
    auto in_place = theta;
    CHECK_THROWS_AS(fuzzyq::kernels::gauss_seidel_sweep(view, 3, 0.9, in_place),
                    std::invalid_argument);
  }
}

TEST_CASE("row-major stencil sweeps across periodic seams equal their reference bitwise",
          "[kernel][stencil][periodic]") {
  std::mt19937_64 rng(56);
  for (std::size_t dims = 1; dims <= 6; ++dims) {
    for (std::size_t actions : {2, 3, 9}) {
      const auto s = random_stencil(rng, dims, actions, 0.1, 6, true);
      // Any wrapped row keeps the table off split9, whose corner offsets are one set for all rows.
      CHECK(fuzzyq::kernels::preferred_theta_layout(s.view(), actions) == ThetaLayout::row_major);
      check_bitwise_against_reference(s.view(), actions, 0.95,
                                      random_vector(rng, s.rows(), -20, 20));
    }
  }
}

TEST_CASE(
    "a stencil sweep over a block of rows, its states numbered from the block, equals the whole "
    "table's rows bitwise",
    "[kernel][stencil][periodic]") {
  // As a distributed solve's rank sweeps its own rows: bases counted from the block's first state
  // (negative for the states below it), theta passed at that state's row of the whole array.
  std::mt19937_64 rng(57);
  for (std::size_t dims = 1; dims <= 6; ++dims) {
    for (std::size_t actions : {1, 3, 9}) {
      for (const auto rule : {fuzzyq::kernels::RowRule::paper, fuzzyq::kernels::RowRule::self}) {
        const auto s = random_stencil(rng, dims, actions, 0.1, 6, dims % 2 == 0);
        const std::size_t states = s.states(), m = actions;
        const auto theta = random_vector(rng, s.rows(), -20, 20);
        std::vector<double> want(theta.size());
        fuzzyq::kernels::jacobi_sweep_reference(s.view(), m, 0.95, theta, want, rule);
        std::uniform_int_distribution<std::size_t> at(0, states);
        std::size_t b = at(rng), e = at(rng);
        if (b > e) std::swap(b, e);
        std::vector<std::int32_t> base(s.base().begin() + static_cast<std::ptrdiff_t>(b * m),
                                       s.base().begin() + static_cast<std::ptrdiff_t>(e * m));
        for (auto& v : base) v -= static_cast<std::int32_t>(b);
        fuzzyq::kernels::StencilView block = s.view();
        block.base = base;
        block.frac = block.frac.subspan(b * m * dims, (e - b) * m * dims);
        block.reward = block.reward.subspan(b * m, (e - b) * m);
        if (!block.terminal.empty()) block.terminal = block.terminal.subspan(b * m, (e - b) * m);
        if (!block.wrap.empty()) block.wrap = block.wrap.subspan(b * m, (e - b) * m);
        const std::span<const double> from = std::span<const double>(theta).subspan(b * m);
        // Two row ranges of the block, as the rows that read no ghost and the rest.
        const std::size_t rows = (e - b) * m, mid = rows / 3;
        for (int threads : {1, 2}) {
          std::vector<double> next(theta.size(), -1.0);
          const std::span<double> into = std::span<double>(next).subspan(b * m);
          const double change = tbb::task_arena(threads).execute([&] {
            return std::max(
                fuzzyq::kernels::jacobi_sweep(block, m, 0.95, from, into, {mid, rows}, rule),
                fuzzyq::kernels::jacobi_sweep(block, m, 0.95, from, into, {0, mid}, rule));
          });
          double want_change = 0.0;
          for (std::size_t r = b * m; r < e * m; ++r) {
            CHECK(next[r] == want[r]);
            want_change = std::max(want_change, std::fabs(want[r] - theta[r]));
          }
          CHECK(change == want_change);
          // Nothing outside the block's rows is written.
          CHECK(std::count(next.begin(), next.end(), -1.0) ==
                static_cast<std::ptrdiff_t>(theta.size() - rows));
        }
      }
    }
  }
}

TEST_CASE("the stencil reference equals CSR rows built from the same cells", "[kernel][stencil]") {
  std::mt19937_64 rng(52);
  for (std::size_t dims : {1, 2, 4}) {
    const auto s = random_stencil(rng, dims, 9, 0.1, 6, dims != 4);
    const auto csr = fuzzyq::test::stencil_as_csr(s);
    const auto theta = random_vector(rng, s.rows(), -20, 20);
    std::vector<double> a(s.rows()), b(s.rows());
    fuzzyq::kernels::jacobi_sweep_reference(s.view(), 9, 0.95, theta, a);
    fuzzyq::kernels::jacobi_sweep_reference(csr.view(), 9, 0.95, theta, b);
    CHECK(a == b);
  }
}

TEST_CASE(
    "split9 Jacobi sweeps equal the reference bitwise on any thread count; Gauss-Seidel to "
    "rounding",
    "[kernel][stencil]") {
  std::mt19937_64 rng(53);
  // Every dimension the split9 body is compiled for (3 to kMaxStencilDims = 8: 1 to 32 weight
  // vectors per row), small grids beyond 6 so that the 256-corner reference stays quick.
  for (std::size_t dims = 3; dims <= fuzzyq::kernels::kMaxStencilDims; ++dims) {
    const auto s =
        random_stencil(rng, dims, 9, dims == 4 || dims == 7 ? 0.1 : 0.0, dims > 6 ? 3 : 6);
    if (!fuzzyq::test::split9_sweeps(s.view(), 9)) return;
    const auto theta = random_vector(rng, s.rows(), -20, 20);
    const double scale = fuzzyq::test::max_abs(theta);
    std::vector<double> want(s.rows());
    fuzzyq::kernels::jacobi_sweep_reference(s.view(), 9, 0.95, theta, want);

    std::vector<double> split(s.rows());
    fuzzyq::kernels::to_theta_layout(ThetaLayout::split9, 9, theta, split);
    for (int threads : {1, 2, 4}) {
      std::vector<double> next(s.rows()), back(s.rows());
      tbb::task_arena(threads).execute([&] {
        fuzzyq::kernels::jacobi_sweep(s.view(), 9, 0.95, split, next, ThetaLayout::split9);
      });
      fuzzyq::kernels::from_theta_layout(ThetaLayout::split9, 9, next, back);
      REQUIRE(back == want);
    }
    // Gauss-Seidel: the same in-place order, so the same values to rounding.
    auto gs_ref = theta;
    fuzzyq::kernels::gauss_seidel_sweep_reference(s.view(), 9, 0.95, gs_ref);
    auto gs = split;
    fuzzyq::kernels::gauss_seidel_sweep(s.view(), 9, 0.95, gs, ThetaLayout::split9);
    std::vector<double> back(s.rows());
    fuzzyq::kernels::from_theta_layout(ThetaLayout::split9, 9, gs, back);
    for (std::size_t r = 0; r < s.rows(); ++r)
      REQUIRE(back[r] == Approx(gs_ref[r]).margin(1e-11 * scale));
  }
}

TEST_CASE(
    "the split9 sweep over a window of theta equals the reference on the window's own rows, "
    "bitwise",
    "[kernel][stencil]") {
  std::mt19937_64 rng(57);
  for (std::size_t dims = 3; dims <= 6; ++dims) {
    const auto s = random_stencil(rng, dims, 9, dims == 4 ? 0.1 : 0.0, 5);
    if (!fuzzyq::test::split9_sweeps(s.view(), 9)) return;
    const auto full = s.view();
    const std::size_t states = s.rows() / 9, a = states / 3, b = 2 * states / 3;
    // The own states [a, b), numbered from a: corner states below a are negative.
    std::vector<std::int32_t> base(full.base.begin() + 9 * a, full.base.begin() + 9 * b);
    for (auto& v : base) v -= static_cast<std::int32_t>(a);
    fuzzyq::kernels::StencilView own = full;
    own.base = base;
    own.frac = full.frac.subspan(9 * a * dims, 9 * (b - a) * dims);
    own.reward = full.reward.subspan(9 * a, 9 * (b - a));
    if (!full.terminal.empty()) own.terminal = full.terminal.subspan(9 * a, 9 * (b - a));

    const auto theta = random_vector(rng, s.rows(), -20, 20);
    std::vector<double> want(s.rows());
    fuzzyq::kernels::jacobi_sweep_reference(full, 9, 0.95, theta, want);
    std::vector<double> split(s.rows());
    fuzzyq::kernels::to_theta_layout(ThetaLayout::split9, 9, theta, split);
    const std::size_t rows = own.rows(), middle = 9 * ((b - a) / 2);
    for (int threads : {1, 2, 4}) {
      std::vector<double> next(s.rows(), 0.0), back(s.rows());
      double change = 0.0;
      tbb::task_arena(threads).execute([&] {
        // In two ranges, as a distributed sweep does (interior rows, then the rest).
        change = std::max(fuzzyq::kernels::jacobi_sweep_split9_window(own, 0.95, split, next,
                                                                      states, a, {middle, rows}),
                          fuzzyq::kernels::jacobi_sweep_split9_window(own, 0.95, split, next,
                                                                      states, a, {0, middle}));
      });
      fuzzyq::kernels::from_theta_layout(ThetaLayout::split9, 9, next, back);
      double want_change = 0.0;
      for (std::size_t r = 9 * a; r < 9 * b; ++r) {
        REQUIRE(back[r] == want[r]);
        want_change = std::max(want_change, std::abs(want[r] - theta[r]));
      }
      for (std::size_t r = 0; r < 9 * a; ++r) REQUIRE(back[r] == 0.0);  // outside: untouched
      CHECK(change == want_change);
    }
    std::vector<double> next(s.rows());
    CHECK_THROWS_WITH(
        fuzzyq::kernels::jacobi_sweep_split9_window(own, 0.95, split, next, states, a, {0, 10}),
        Catch::Contains("not whole states"));
    CHECK_THROWS_WITH(
        fuzzyq::kernels::jacobi_sweep_split9_window(own, 0.95, split, next, states, states, {0, 9}),
        Catch::Contains("from state"));
  }
}

TEST_CASE("split9 needs 9 actions and at least 3 dimensions", "[kernel][stencil]") {
  std::mt19937_64 rng(54);
  const auto two = random_stencil(rng, 2, 9);
  CHECK(fuzzyq::kernels::preferred_theta_layout(two.view(), 9) == ThetaLayout::row_major);
  const auto four = random_stencil(rng, 4, 4);
  CHECK(fuzzyq::kernels::preferred_theta_layout(four.view(), 4) == ThetaLayout::row_major);
  std::vector<double> theta(two.rows()), next(two.rows());
  CHECK_THROWS(fuzzyq::kernels::jacobi_sweep(two.view(), 9, 0.9, theta, next, ThetaLayout::split9));
}

TEST_CASE("theta layouts round-trip", "[kernel]") {
  std::mt19937_64 rng(55);
  const auto theta = random_vector(rng, 9 * 31, -1, 1);
  std::vector<double> split(theta.size()), back(theta.size());
  fuzzyq::kernels::to_theta_layout(ThetaLayout::split9, 9, theta, split);
  CHECK(split[8 * 31 + 5] == theta[5 * 9 + 8]);
  CHECK(split[8 * 7 + 3] == theta[7 * 9 + 3]);
  fuzzyq::kernels::from_theta_layout(ThetaLayout::split9, 9, split, back);
  CHECK(back == theta);
}

TEST_CASE("Gauss-Seidel in a given visiting order equals its reference in that order",
          "[kernel][stencil][order]") {
  std::mt19937_64 rng(57);
  for (std::size_t dims : {2, 4}) {
    for (std::size_t actions : {3, 9}) {
      const auto s = random_stencil(rng, dims, actions, 0.1);
      const std::size_t states = s.states();
      std::vector<std::int32_t> state_order(states), action_order(actions);
      for (std::size_t i = 0; i < states; ++i) state_order[i] = static_cast<std::int32_t>(i);
      for (std::size_t j = 0; j < actions; ++j) action_order[j] = static_cast<std::int32_t>(j);
      std::shuffle(state_order.begin(), state_order.end(), rng);
      std::shuffle(action_order.begin(), action_order.end(), rng);
      const fuzzyq::kernels::VisitOrder order{state_order, action_order};
      const auto theta = random_vector(rng, s.rows(), -20, 20);
      auto want = theta, got = theta, natural = theta;
      const double want_change =
          fuzzyq::kernels::gauss_seidel_sweep_reference(s.view(), actions, 0.95, want, order);
      CHECK(fuzzyq::kernels::gauss_seidel_sweep(s.view(), actions, 0.95, got,
                                                ThetaLayout::row_major, order) == want_change);
      CHECK(got == want);
      // The order matters: index order gives another iterate.
      fuzzyq::kernels::gauss_seidel_sweep_reference(s.view(), actions, 0.95, natural);
      CHECK(natural != want);
      // CSR rows of the same cells, in the same order.
      const auto csr = fuzzyq::test::stencil_as_csr(s);
      auto c = theta;
      fuzzyq::kernels::gauss_seidel_sweep(csr.view(), actions, 0.95, c, order);
      CHECK(c == want);
      if (fuzzyq::kernels::preferred_theta_layout(s.view(), actions) == ThetaLayout::split9) {
        std::vector<double> split(s.rows()), back(s.rows());
        fuzzyq::kernels::to_theta_layout(ThetaLayout::split9, actions, theta, split);
        fuzzyq::kernels::gauss_seidel_sweep(s.view(), actions, 0.95, split, ThetaLayout::split9,
                                            order);
        fuzzyq::kernels::from_theta_layout(ThetaLayout::split9, actions, split, back);
        for (std::size_t r = 0; r < s.rows(); ++r)
          REQUIRE(back[r] == Approx(want[r]).margin(1e-11 * fuzzyq::test::max_abs(theta)));
      }
    }
  }
}

TEST_CASE("theta layouts refuse shapes they would write outside of", "[kernel]") {
  std::vector<double> a(36), b(36), c(35);
  CHECK_THROWS(fuzzyq::kernels::to_theta_layout(ThetaLayout::split9, 4, a, b));
  CHECK_THROWS(fuzzyq::kernels::to_theta_layout(ThetaLayout::row_major, 9, a, c));
  CHECK_THROWS(fuzzyq::kernels::from_theta_layout(ThetaLayout::split9, 9, c, c));
  CHECK_NOTHROW(fuzzyq::kernels::to_theta_layout(ThetaLayout::split9, 9, a, b));
}
