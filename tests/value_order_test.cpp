// SPDX-License-Identifier: MIT
// The value order (SerialOrder::value, fuzzyq/value_order.hpp) and block Gauss-Seidel in a visit
// order: the order's structure, the kernels against their reference twins and the serial sweep
// (the split9 form's: block_gauss_seidel_test.cpp), the orders the kernels refuse, and solves in
// it that reach the one fixed point.
#include <tbb/task_arena.h>
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <numeric>
#include <random>
#include <type_traits>
#include <vector>

#include "fuzzyq/checkpoint_files.hpp"
#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/theta_layout.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "fuzzyq/value_order.hpp"
#include "fuzzyq/warm_start.hpp"
#include "random_problem.hpp"
#include "split9_copy.hpp"

using fuzzyq::Variant;
using fuzzyq::kernels::RowRule;
using fuzzyq::kernels::ThetaLayout;
using fuzzyq::test::max_abs_diff;
using fuzzyq::test::random_vector;

namespace {

template <class View>
double block_sweep(const View& view, std::size_t actions, const std::vector<double>& theta,
                   std::vector<double>& next, std::size_t blocks, RowRule rule,
                   const std::vector<std::int32_t>& order) {
  if constexpr (std::is_same_v<View, fuzzyq::kernels::StencilView>) {
    return fuzzyq::kernels::block_gauss_seidel_sweep(view, actions, 0.95, theta, next, blocks,
                                                     ThetaLayout::row_major, rule, order);
  } else {
    return fuzzyq::kernels::block_gauss_seidel_sweep(view, actions, 0.95, theta, next, blocks, rule,
                                                     order);
  }
}

template <class View>
void check_ordered_blocks(std::mt19937_64& rng, const View& view, std::size_t actions,
                          std::size_t states, const std::vector<double>& theta) {
  for (RowRule rule : {RowRule::paper, RowRule::self}) {
    for (std::size_t blocks : {std::size_t{1}, std::size_t{2}, std::size_t{3}, std::size_t{7}}) {
      if (blocks > states) continue;
      const auto order = fuzzyq::test::random_block_order(rng, states, blocks);
      std::vector<double> want(theta.size());
      const double want_change = fuzzyq::kernels::block_gauss_seidel_sweep_reference(
          view, actions, 0.95, theta, want, blocks, rule, order);
      for (int threads : {1, 2, 4}) {
        std::vector<double> got(theta.size(), -1.0);
        const double change = tbb::task_arena(threads).execute(
            [&] { return block_sweep(view, actions, theta, got, blocks, rule, order); });
        CHECK(got == want);
        CHECK(change == want_change);
      }
      // One block in an order is the serial sweep in that order.
      if (blocks == 1) {
        auto serial = theta;
        if constexpr (std::is_same_v<View, fuzzyq::kernels::StencilView>) {
          fuzzyq::kernels::gauss_seidel_sweep(view, actions, 0.95, serial, ThetaLayout::row_major,
                                              {order, {}}, rule);
        } else {
          fuzzyq::kernels::gauss_seidel_sweep(view, actions, 0.95, serial, {order, {}}, rule);
        }
        CHECK(want == serial);
      }
    }
  }
}

}  // namespace

TEST_CASE("block Gauss-Seidel in a visit order equals its reference bitwise for any thread count",
          "[kernel][block][value-order]") {
  std::mt19937_64 rng(90);
  for (std::size_t actions : {1, 3, 9}) {
    const auto t = fuzzyq::test::random_table(rng, {50, actions, 8, 10.0, 0.0, 0.1});
    check_ordered_blocks(rng, t.view(), actions, t.states(), random_vector(rng, t.rows(), -20, 20));
  }
  for (std::size_t dims : {1, 2, 4}) {
    const auto s = fuzzyq::test::random_stencil(rng, dims, 9, 0.1, 5, dims == 2);
    check_ordered_blocks(rng, s.view(), 9, s.states(), random_vector(rng, s.rows(), -20, 20));
  }
}

TEST_CASE("block Gauss-Seidel refuses an order that is not its blocks' states",
          "[kernel][block][value-order]") {
  std::mt19937_64 rng(92);
  const auto t = fuzzyq::test::random_table(rng, {10, 2, 4});
  const auto theta = random_vector(rng, t.rows(), -1, 1);
  std::vector<double> next(t.rows());
  const auto sweep = [&](const std::vector<std::int32_t>& order) {
    return fuzzyq::kernels::block_gauss_seidel_sweep(t.view(), 2, 0.9, theta, next, 2,
                                                     RowRule::paper, order);
  };
  std::vector<std::int32_t> order(10);
  std::iota(order.begin(), order.end(), 0);
  CHECK_NOTHROW(sweep(order));
  CHECK_THROWS_WITH(sweep({0, 1, 2}), Catch::Matchers::Contains("3 states for a table of 10"));
  auto across = order;
  std::swap(across[4], across[5]);  // state 5 belongs to block 1, [5, 10)
  CHECK_THROWS_WITH(sweep(across), Catch::Matchers::Contains("outside block 0's states [0, 5)"));
  auto twice = order;
  twice[3] = 2;
  CHECK_THROWS_WITH(sweep(twice), Catch::Matchers::Contains("state 2 a second time"));
  auto negative = order;
  negative[0] = -1;
  CHECK_THROWS(sweep(negative));
  CHECK_THROWS(fuzzyq::kernels::block_gauss_seidel_sweep_reference(t.view(), 2, 0.9, theta, next, 2,
                                                                   RowRule::paper, across));
}

TEST_CASE("the value order: slices and runs in decreasing largest value, a permutation",
          "[value-order]") {
  std::mt19937_64 rng(93);
  const fuzzyq::GridShape shape{{5, 4, 3}, {2}};
  const std::size_t states = 60, actions = 2;
  const fuzzyq::ValueSlices slices = fuzzyq::value_slices(&shape, states);
  CHECK(slices.run == 3);
  CHECK(slices.states == 60);  // 5 x 4 x 3 states are fewer than kValueSliceStates
  const fuzzyq::GridShape big{{100, 50, 41}, {2}};
  CHECK(fuzzyq::value_slices(&big, 100 * 50 * 41).states == 50 * 41);  // 100 x 50 x 41 > 4096
  CHECK(fuzzyq::value_slices(nullptr, 7).states == 7);
  CHECK(fuzzyq::value_slices(nullptr, 7).run == 1);

  const auto theta = random_vector(rng, states * actions, -5, 5);
  const auto value = [&](std::int32_t s) {
    return std::max(theta[2 * static_cast<std::size_t>(s)],
                    theta[2 * static_cast<std::size_t>(s) + 1]);
  };
  for (const fuzzyq::ValueSlices vs :
       {fuzzyq::ValueSlices{12, 3}, fuzzyq::ValueSlices{60, 1}, fuzzyq::ValueSlices{4, 4}}) {
    const auto order = fuzzyq::value_order(theta, states, actions, vs);
    auto sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<std::int32_t> every(states);
    std::iota(every.begin(), every.end(), 0);
    REQUIRE(sorted == every);
    double last_slice = INFINITY;
    for (std::size_t k = 0; k < states; k += vs.states) {
      // A slice's states are consecutive in the order, and its largest value is at most the
      // previous slice's.
      const std::int32_t first =
          *std::min_element(order.begin() + static_cast<std::ptrdiff_t>(k),
                            order.begin() + static_cast<std::ptrdiff_t>(k + vs.states));
      CHECK(first % static_cast<std::int32_t>(vs.states) == 0);
      double largest = -INFINITY, last_run = INFINITY;
      for (std::size_t j = k; j < k + vs.states; j += vs.run) {
        // A run: the states of one run of the grid, in decreasing value.
        double run_largest = -INFINITY;
        const std::int32_t run_first =
            *std::min_element(order.begin() + static_cast<std::ptrdiff_t>(j),
                              order.begin() + static_cast<std::ptrdiff_t>(j + vs.run));
        CHECK(run_first % static_cast<std::int32_t>(vs.run) == 0);
        for (std::size_t i = j; i < j + vs.run; ++i) {
          CHECK(order[i] / static_cast<std::int32_t>(vs.states) ==
                first / static_cast<std::int32_t>(vs.states));
          CHECK(order[i] / static_cast<std::int32_t>(vs.run) ==
                run_first / static_cast<std::int32_t>(vs.run));
          if (i > j) CHECK(value(order[i]) <= value(order[i - 1]));
          run_largest = std::max(run_largest, value(order[i]));
        }
        CHECK(run_largest <= last_run);
        last_run = run_largest;
        largest = std::max(largest, run_largest);
      }
      CHECK(largest <= last_slice);
      last_slice = largest;
    }
  }
  // No start: every value is 0, and ties keep index order.
  const auto flat = fuzzyq::value_order({}, states, actions, slices);
  std::vector<std::int32_t> index(states);
  std::iota(index.begin(), index.end(), 0);
  CHECK(flat == index);
  CHECK_THROWS(fuzzyq::value_order(theta, states + 1, actions, slices));
  CHECK_THROWS(fuzzyq::value_order(theta, states, actions, {12, 5}));

  // Regrouped by blocks: each block's range holds its own states, in the order's order.
  const auto order = fuzzyq::value_order(theta, states, actions, {12, 3});
  for (std::size_t blocks : {1, 2, 7, 60}) {
    const auto grouped = fuzzyq::order_within_blocks(order, blocks);
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t lo = b * states / blocks, hi = (b + 1) * states / blocks;
      std::vector<std::int32_t> want;
      for (std::int32_t s : order) {
        if (static_cast<std::size_t>(s) >= lo && static_cast<std::size_t>(s) < hi)
          want.push_back(s);
      }
      CHECK(std::vector<std::int32_t>(grouped.begin() + static_cast<std::ptrdiff_t>(lo),
                                      grouped.begin() + static_cast<std::ptrdiff_t>(hi)) == want);
    }
  }
  CHECK_THROWS(fuzzyq::order_within_blocks(order, 0));
  CHECK_THROWS(fuzzyq::order_within_blocks(order, 61));
  auto repeated = order;
  repeated[1] = repeated[0];
  CHECK_THROWS_WITH(fuzzyq::order_within_blocks(repeated, 2),
                    Catch::Matchers::Contains("more than once"));
  auto outside = order;
  outside[5] = 60;
  CHECK_THROWS_WITH(fuzzyq::order_within_blocks(outside, 3),
                    Catch::Matchers::Contains("state 60, outside them"));
  auto with_nan = theta;
  with_nan[7] = NAN;
  with_nan[6] = NAN;
  CHECK_THROWS_WITH(fuzzyq::value_order(with_nan, states, actions, slices),
                    Catch::Matchers::Contains("state 3 of the start"));
}

TEST_CASE("solves in the value order reach the one fixed point, the same bits on any cores",
          "[solver][value-order]") {
  const fuzzyq::Problem fine =
      fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {13, 13, 5, 5});
  const fuzzyq::Problem coarse =
      fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {7, 7, 3, 3});
  const auto model = fuzzyq::compile_model(fine);
  fuzzyq::SolverOptions o;
  o.bound = 0.49;
  o.threads = 2;
  const auto c = fuzzyq::solve(fuzzyq::compile_model(coarse), Variant::parallel, o);
  fuzzyq::SolveStart warm;
  warm.theta = fuzzyq::interpolate_theta(coarse, c.theta, fine);
  const auto jacobi = fuzzyq::solve(model, Variant::parallel, o, {}, warm);
  fuzzyq::SolverOptions by_value = o;
  by_value.serial_order = fuzzyq::SerialOrder::value;
  for (Variant v :
       {Variant::serial_self, Variant::block_gs_self, Variant::serial, Variant::block_gs}) {
    const auto r = fuzzyq::solve(model, v, by_value, {}, warm);
    CHECK(r.options.serial_order == fuzzyq::SerialOrder::value);
    CHECK(r.error_bound() <= 0.49);
    CHECK(max_abs_diff(r.theta, jacobi.theta) <= r.error_bound() + jacobi.error_bound());
    // The order differs from index order, and so does the solve.
    const auto in_c = fuzzyq::solve(model, v, o, {}, warm);
    CHECK(in_c.theta != r.theta);
    const auto again =
        tbb::task_arena(1).execute([&] { return fuzzyq::solve(model, v, by_value, {}, warm); });
    CHECK(again.theta == r.theta);
    CHECK(again.iterations == r.iterations);
  }
  // A resume continues in the order its first start gave (SolveStart::value_order), bitwise.
  for (Variant v : {Variant::serial_self, Variant::block_gs_self}) {
    const auto whole = fuzzyq::solve(model, v, by_value, {}, warm);
    fuzzyq::SolverOptions capped = by_value;
    capped.max_iter = 5;
    const auto part = fuzzyq::solve(model, v, capped, {}, warm);
    REQUIRE(part.value_order.size() == model.states());
    CHECK(part.value_order == whole.value_order);
    const auto resumed = fuzzyq::solve(model, v, by_value, {}, fuzzyq::continue_from(part));
    CHECK(resumed.iterations == whole.iterations);
    CHECK(resumed.theta == whole.theta);
    CHECK(resumed.value_order == whole.value_order);
  }
  // Without its order a resume has lost the start the order came from; a given order must be a
  // permutation of the states, and belongs to a value-ordered solve.
  fuzzyq::SolveStart resumed = warm;
  resumed.iterations = 3;
  resumed.deltas = {1.0, 0.5, 0.25};
  CHECK_THROWS_WITH(fuzzyq::solve(model, Variant::block_gs_self, by_value, {}, resumed),
                    Catch::Matchers::Contains("does not carry its order"));
  resumed.value_order = fuzzyq::solve(model, Variant::serial, by_value, {}, warm).value_order;
  resumed.value_order[4] = resumed.value_order[2];
  CHECK_THROWS_WITH(fuzzyq::solve(model, Variant::block_gs_self, by_value, {}, resumed),
                    Catch::Matchers::Contains("more than once"));
  resumed.value_order.pop_back();
  CHECK_THROWS_WITH(fuzzyq::solve(model, Variant::serial, by_value, {}, resumed),
                    Catch::Matchers::Contains("a visit order of 4224 states for a table of 4225"));
  CHECK_THROWS_WITH(fuzzyq::solve(model, Variant::serial, o, {}, resumed),
                    Catch::Matchers::Contains("is a serial_order = value solve's"));
  CHECK(fuzzyq::solve(model, Variant::serial, o, {}, warm).value_order.empty());
  CHECK(fuzzyq::parse_serial_order("value") == fuzzyq::SerialOrder::value);
  CHECK(fuzzyq::to_string(fuzzyq::SerialOrder::value) == "value");
  CHECK_THROWS(fuzzyq::serial_visit(fuzzyq::SerialOrder::value, model.shape()));
}

TEST_CASE("a value-ordered solve's checkpoint keeps its order, checked on reading",
          "[io][value-order][resume]") {
  namespace fs = std::filesystem;
  const fuzzyq::Problem fine =
      fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {9, 9, 5, 5});
  const fuzzyq::Problem coarse =
      fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {5, 5, 3, 3});
  const auto model = fuzzyq::compile_model(fine);
  fuzzyq::SolverOptions o;
  o.bound = 0.49;
  o.serial_order = fuzzyq::SerialOrder::value;
  fuzzyq::SolveStart warm;
  warm.theta = fuzzyq::interpolate_theta(
      coarse, fuzzyq::solve(fuzzyq::compile_model(coarse), Variant::parallel, o).theta, fine);
  const auto whole = fuzzyq::solve(model, Variant::serial_self, o, {}, warm);
  fuzzyq::SolverOptions capped = o;
  capped.max_iter = 4;
  const auto part = fuzzyq::solve(model, Variant::serial_self, capped, {}, warm);
  const fs::path dir = fs::temp_directory_path() / "fuzzyq-value-order-checkpoint-test";
  fs::remove_all(dir);
  fuzzyq::write_checkpoint(dir / "ck", fine, o,
                           {{Variant::serial_self, 1, fuzzyq::continue_from(part)}});
  CHECK(fs::exists(dir / "ck" / "order-serial-self.npy"));
  const auto entries = fuzzyq::read_checkpoint(dir / "ck", fine, o);
  REQUIRE(entries.size() == 1);
  CHECK(entries[0].start.value_order == part.value_order);
  const auto resumed = fuzzyq::solve(model, Variant::serial_self, o, {}, entries[0].start);
  CHECK(resumed.theta == whole.theta);
  CHECK(resumed.iterations == whole.iterations);
  // An order written whole, its checksum right, but no permutation: refused, naming the state.
  fuzzyq::SolveStart forged = fuzzyq::continue_from(part);
  forged.value_order[3] = forged.value_order[0];
  fuzzyq::write_checkpoint(dir / "forged", fine, o, {{Variant::serial_self, 1, forged}});
  CHECK_THROWS_WITH(fuzzyq::read_checkpoint(dir / "forged", fine, o),
                    Catch::Matchers::Contains("order-serial-self.npy") &&
                        Catch::Matchers::Contains("more than once"));
  fs::remove_all(dir);
}
