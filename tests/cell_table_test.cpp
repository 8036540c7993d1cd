// SPDX-License-Identifier: MIT
// The cell-major form of stencil tables (kernels/cell_table.hpp): its grouping, and its Jacobi
// sweep bitwise equal to the reference stencil sweep for every shape, rule and thread count.
#include <tbb/task_arena.h>
#include <catch2/catch.hpp>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "fuzzyq/kernels/cell_table.hpp"
#include "fuzzyq/kernels/jacobi_sweep.hpp"
#include "random_problem.hpp"

using fuzzyq::kernels::CellTable;
using fuzzyq::kernels::RowRule;
using fuzzyq::test::random_stencil;
using fuzzyq::test::random_vector;

namespace {

// The cell sweep against the reference on 1, 2 and 4 threads, values and change bitwise.
void check_cell_sweep(const fuzzyq::StencilTable& s, RowRule rule, std::mt19937_64& rng) {
  const auto view = s.view();
  const CellTable cells = tbb::task_arena(2).execute(
      [&] { return fuzzyq::kernels::build_cell_table(view, s.actions()); });
  const auto theta = random_vector(rng, s.rows(), -20, 20);
  std::vector<double> want(s.rows());
  const double want_change =
      fuzzyq::kernels::jacobi_sweep_reference(view, s.actions(), 0.95, theta, want, rule);
  for (int threads : {1, 2, 4}) {
    std::vector<double> got(s.rows(), -1.0);
    const double change = tbb::task_arena(threads).execute(
        [&] { return fuzzyq::kernels::jacobi_sweep(cells, 0.95, theta, got, rule); });
    CHECK(got == want);
    CHECK(change == want_change);
  }
}

}  // namespace

TEST_CASE("cell-major groups hold every row once, each group one cell in cell order",
          "[kernel][cells]") {
  std::mt19937_64 rng(70);
  for (bool periodic : {false, true}) {
    for (std::size_t dims : {1, 2, 3, 5}) {
      // Few points per dimension: few cells, so that groups fill up and cells split into several.
      const auto s = random_stencil(rng, dims, 7, 0.2, 3, periodic);
      const auto v = s.view();
      const CellTable c = fuzzyq::kernels::build_cell_table(v, s.actions());
      REQUIRE(c.rows == s.rows());
      std::vector<int> seen(s.rows(), 0);
      std::tuple<std::int64_t, int> previous{-1, -1};
      REQUIRE(c.first.size() == c.groups() + 1);
      CHECK(c.first.front() == 0);
      CHECK(c.first.back() == static_cast<std::int64_t>(s.rows()));
      for (std::size_t g = 0; g < c.groups(); ++g) {
        const std::size_t n = c.count(g);
        REQUIRE(n >= 1);
        REQUIRE(n <= 8);
        const int wrap = c.wrap.empty() ? 0 : c.wrap[g];
        const std::tuple<std::int64_t, int> key{c.base[g], wrap};
        CHECK(key >= previous);  // cells in order; a full cell continues in the next group
        previous = key;
        for (auto p = static_cast<std::size_t>(c.first[g]);
             p < static_cast<std::size_t>(c.first[g + 1]); ++p) {
          const auto r = static_cast<std::size_t>(c.row[p]);
          ++seen[r];
          CHECK(v.base[r] == c.base[g]);
          CHECK(v.wrap_mask(r) == wrap);
          CHECK(c.action[p] == static_cast<std::int32_t>(r % s.actions()));
          CHECK(c.reward[p] == v.reward[r]);
          for (std::size_t k = 0; k < dims; ++k) CHECK(c.fractions(k)[p] == v.frac[r * dims + k]);
          CHECK((!c.terminal.empty() && c.terminal[p] != 0) == v.is_terminal(r));
        }
      }
      CHECK(std::set<int>(seen.begin(), seen.end()) == std::set<int>{1});
      CHECK(c.rows_per_group() > 4.0);
      // A cell's rows in row order (the build's chunks run side by side, and place their rows as
      // one pass would), so the table is the same in any arena.
      for (std::size_t g = 0; g < c.groups(); ++g) {
        for (auto p = static_cast<std::size_t>(c.first[g]) + 1;
             p < static_cast<std::size_t>(c.first[g + 1]); ++p)
          CHECK(c.row[p - 1] < c.row[p]);
        if (g > 0 && c.base[g - 1] == c.base[g] && (c.wrap.empty() || c.wrap[g - 1] == c.wrap[g]))
          CHECK(c.row[static_cast<std::size_t>(c.first[g]) - 1] < c.row[c.first[g]]);
      }
      for (int threads : {1, 3, 4}) {
        const CellTable other = tbb::task_arena(threads).execute(
            [&] { return fuzzyq::kernels::build_cell_table(v, s.actions()); });
        CHECK(other.row == c.row);
        CHECK(other.base == c.base);
        CHECK(other.first == c.first);
        CHECK(other.frac == c.frac);
      }
    }
  }
}

TEST_CASE("the cell-major Jacobi sweep equals the reference bitwise for every shape and rule",
          "[kernel][cells]") {
  std::mt19937_64 rng(71);
  for (RowRule rule : {RowRule::paper, RowRule::self}) {
    for (bool periodic : {false, true}) {
      for (std::size_t dims = 1; dims <= 8; ++dims) {
        const std::vector<std::size_t> counts =
            dims <= 4 ? std::vector<std::size_t>{1, 2, 3, 5, 8, 9, 15, 17, 25, 70}
                      : std::vector<std::size_t>{1, 3, 9, 12};
        for (std::size_t actions : counts) {
          INFO("dims " << dims << ", actions " << actions << ", periodic " << periodic
                       << ", self rule " << (rule == RowRule::self));
          // Many rows per cell (up to 3 points per dimension) and few (up to 6, random cells).
          for (std::size_t points : {3, dims <= 4 ? 6 : 3}) {
            check_cell_sweep(random_stencil(rng, dims, actions, 0.1, points, periodic), rule, rng);
          }
        }
      }
    }
  }
}

TEST_CASE("the cell-major form refuses tables it cannot hold", "[kernel][cells]") {
  std::mt19937_64 rng(72);
  const auto s = random_stencil(rng, 2, 4);
  CHECK_THROWS_WITH(fuzzyq::kernels::build_cell_table(s.view(), 3),
                    Catch::Contains("not a multiple of 3 actions"));
  const CellTable c = fuzzyq::kernels::build_cell_table(s.view(), 4);
  std::vector<double> theta(s.rows()), next(s.rows() - 1);
  CHECK_THROWS_WITH(fuzzyq::kernels::jacobi_sweep(c, 0.9, theta, next),
                    Catch::Contains("entries for a cell table of"));
}
