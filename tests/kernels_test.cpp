// SPDX-License-Identifier: MIT
// Every fast kernel against its plain reference twin, bitwise, on random tables and on 1, 2 and 4
// threads (the Ginkgo habit: the reference is the oracle).
#include <tbb/task_arena.h>
#include <catch2/catch.hpp>
#include <random>
#include <vector>

#include "fuzzyq/kernels/gauss_seidel_sweep.hpp"
#include "fuzzyq/kernels/greedy_actions.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "random_problem.hpp"

using fuzzyq::test::random_table;
using fuzzyq::test::random_vector;
using fuzzyq::test::RandomTableSpec;

namespace {

// Sizes that give one block, many blocks (the Jacobi grain is 4096 rows), and more actions than the
// stack scratch holds.
const std::vector<RandomTableSpec> kSpecs = {
    {40, 9, 16, 10.0, 0.0, 0.0},
    {2500, 9, 16, 10.0, -5.0, 0.1},
    {300, 70, 4, 1.0, -1.0, 0.0},
    {5000, 1, 2, 1.0, 0.0, 0.5},
};

}  // namespace

TEST_CASE("jacobi_sweep equals its reference bitwise for 1, 2 and 4 threads", "[kernel]") {
  std::mt19937_64 rng(42);
  for (const auto& spec : kSpecs) {
    const auto table = random_table(rng, spec);
    const auto theta = random_vector(rng, table.rows(), -50.0, 50.0);
    std::vector<double> want(table.rows());
    const double want_change =
        fuzzyq::kernels::jacobi_sweep_reference(table.view(), spec.actions, 0.95, theta, want);
    for (int threads : {1, 2, 4}) {
      std::vector<double> got(table.rows());
      const double change = tbb::task_arena(threads).execute([&] {
        return fuzzyq::kernels::jacobi_sweep(table.view(), spec.actions, 0.95, theta, got);
      });
      CHECK(got == want);
      CHECK(change == want_change);
    }
  }
}

TEST_CASE("gauss_seidel_sweep equals its reference bitwise", "[kernel]") {
  std::mt19937_64 rng(43);
  for (const auto& spec : kSpecs) {
    const auto table = random_table(rng, spec);
    auto got = random_vector(rng, table.rows(), -50.0, 50.0);
    auto want = got;
    for (int sweep = 0; sweep < 3; ++sweep) {
      const double c1 = fuzzyq::kernels::gauss_seidel_sweep(table.view(), spec.actions, 0.9, got);
      const double c2 =
          fuzzyq::kernels::gauss_seidel_sweep_reference(table.view(), spec.actions, 0.9, want);
      CHECK(c1 == c2);
      CHECK(got == want);
    }
  }
}

TEST_CASE("gauss_seidel_sweep uses values updated earlier in the same sweep", "[kernel]") {
  // Two states, one action: row 1 reads state 0, which row 0 has just set to its reward.
  const fuzzyq::TransitionTable t(2, 1, {0, 1, 2}, {0, 0}, {1.0, 1.0}, {1.0, 0.0}, {1, 0});
  std::vector<double> theta{0.0, 0.0};
  fuzzyq::kernels::gauss_seidel_sweep(t.view(), 1, 0.5, theta);
  CHECK(theta == std::vector<double>{1.0, 0.5});
  std::vector<double> jacobi_in{0.0, 0.0}, jacobi_out(2);
  fuzzyq::kernels::jacobi_sweep(t.view(), 1, 0.5, jacobi_in, jacobi_out);
  CHECK(jacobi_out == std::vector<double>{1.0, 0.0});
}

TEST_CASE("greedy_actions equals its reference, ties to the lowest index", "[kernel]") {
  std::mt19937_64 rng(44);
  for (std::size_t m : {1, 2, 9, 70}) {
    auto theta = random_vector(rng, 3000 * m, -1.0, 1.0);
    // Make ties common: round to a coarse grid.
    for (double& v : theta) v = std::round(v * 4.0) / 4.0;
    std::vector<std::int32_t> want(3000);
    fuzzyq::kernels::greedy_actions_reference(theta, m, want);
    for (int threads : {1, 2, 4}) {
      std::vector<std::int32_t> got(3000, -1);
      tbb::task_arena(threads).execute([&] { fuzzyq::kernels::greedy_actions(theta, m, got); });
      CHECK(got == want);
    }
  }
  const std::vector<double> tied{3.0, 5.0, 5.0, 1.0};
  std::vector<std::int32_t> best(1);
  fuzzyq::kernels::greedy_actions_reference(tied, 4, best);
  CHECK(best[0] == 1);
}
