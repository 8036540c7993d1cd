// SPDX-License-Identifier: MIT
// The self rule (kernels::RowRule::self, the variants parallel-self and serial-self): the fast
// bodies against their reference twins on random tables of every shape, and the theory that makes
// it a valid variant: a monotone gamma-contraction with the paper's fixed point, ahead of the
// paper's iteration from theta_0 = 0.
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
using fuzzyq::kernels::ThetaLayout;
using fuzzyq::test::max_abs_diff;
using fuzzyq::test::random_stencil;
using fuzzyq::test::random_vector;

namespace {

// The fast sweeps with the self rule (the stencil's in the row-major layout).
template <class View>
double jacobi_self(const View& view, std::size_t actions, double gamma,
                   const std::vector<double>& theta, std::vector<double>& next) {
  if constexpr (std::is_same_v<View, fuzzyq::kernels::StencilView>) {
    return fuzzyq::kernels::jacobi_sweep(view, actions, gamma, theta, next, ThetaLayout::row_major,
                                         RowRule::self);
  } else {
    return fuzzyq::kernels::jacobi_sweep(view, actions, gamma, theta, next, RowRule::self);
  }
}

template <class View>
double gauss_seidel_self(const View& view, std::size_t actions, double gamma,
                         std::vector<double>& theta) {
  if constexpr (std::is_same_v<View, fuzzyq::kernels::StencilView>) {
    return fuzzyq::kernels::gauss_seidel_sweep(view, actions, gamma, theta, ThetaLayout::row_major,
                                               {}, RowRule::self);
  } else {
    return fuzzyq::kernels::gauss_seidel_sweep(view, actions, gamma, theta, {}, RowRule::self);
  }
}

template <class View>
void check_self_against_reference(const View& view, std::size_t actions, double gamma,
                                  const std::vector<double>& theta) {
  std::vector<double> want(theta.size());
  const double want_change =
      fuzzyq::kernels::jacobi_sweep_reference(view, actions, gamma, theta, want, RowRule::self);
  for (int threads : {1, 2, 4}) {
    std::vector<double> got(theta.size());
    const double change = tbb::task_arena(threads).execute(
        [&] { return jacobi_self(view, actions, gamma, theta, got); });
    CHECK(got == want);
    CHECK(change == want_change);
  }
  auto a = theta, b = theta;
  CHECK(gauss_seidel_self(view, actions, gamma, a) ==
        fuzzyq::kernels::gauss_seidel_sweep_reference(view, actions, gamma, b, {}, RowRule::self));
  CHECK(a == b);
}

std::vector<double> self_map(const fuzzyq::TransitionTable& t, double gamma,
                             const std::vector<double>& theta) {
  std::vector<double> out(theta.size());
  fuzzyq::kernels::jacobi_sweep_reference(t.view(), t.actions(), gamma, theta, out, RowRule::self);
  return out;
}

std::vector<double> serial_self_map(const fuzzyq::TransitionTable& t, double gamma,
                                    std::vector<double> theta) {
  fuzzyq::kernels::gauss_seidel_sweep_reference(t.view(), t.actions(), gamma, theta, {},
                                                RowRule::self);
  return theta;
}

std::vector<double> paper_map(const fuzzyq::TransitionTable& t, double gamma,
                              const std::vector<double>& theta) {
  std::vector<double> out(theta.size());
  fuzzyq::kernels::jacobi_sweep_reference(t.view(), t.actions(), gamma, theta, out);
  return out;
}

// Random averagers where a row's own state is often among its entries (else the self rule would
// rarely differ from the paper's).
fuzzyq::TransitionTable random_self_table(std::mt19937_64& rng, int trial) {
  fuzzyq::test::RandomTableSpec spec;
  spec.states = 5 + static_cast<std::size_t>(trial % 4) * 5;
  spec.actions = 1 + static_cast<std::size_t>(trial % 5);
  spec.max_entries = 1 + static_cast<std::size_t>(trial % 6);
  spec.terminal_fraction = trial % 3 == 0 ? 0.1 : 0.0;
  const auto t = fuzzyq::test::random_table(rng, spec);
  // Give every third row a self entry of random weight, renormalising the rest.
  std::uniform_real_distribution<double> unit(0.05, 0.95);
  std::vector<std::uint64_t> row_ptr{0};
  std::vector<std::int32_t> col;
  std::vector<double> weight;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double own = r % 3 == 0 ? unit(rng) : 0.0;
    if (own > 0) {
      col.push_back(static_cast<std::int32_t>(r / t.actions()));
      weight.push_back(own);
    }
    for (std::uint64_t k = t.row_ptr()[r]; k < t.row_ptr()[r + 1]; ++k) {
      col.push_back(t.col()[k]);
      weight.push_back(t.weight()[k] * (1.0 - own));
    }
    row_ptr.push_back(col.size());
  }
  return fuzzyq::TransitionTable(t.states(), t.actions(), std::move(row_ptr), std::move(col),
                                 std::move(weight), t.reward(), t.terminal());
}

}  // namespace

TEST_CASE("self-rule sweeps equal their reference bitwise: CSR, float CSR and stencil",
          "[kernel][self]") {
  std::mt19937_64 rng(70);
  for (std::size_t actions : {1, 2, 5, 9, 25, 70}) {
    auto t = random_self_table(rng, static_cast<int>(actions));
    const auto theta = random_vector(rng, t.rows(), -20, 20);
    check_self_against_reference(t.view(), t.actions(), 0.95, theta);
    std::vector<float> w(t.weight().begin(), t.weight().end());
    const fuzzyq::TransitionTableFloat tf(t.states(), t.actions(), t.row_ptr(), t.col(), w,
                                          t.reward(), t.terminal());
    check_self_against_reference(tf.view(), t.actions(), 0.95, theta);
  }
  for (std::size_t dims = 1; dims <= 6; ++dims) {
    for (std::size_t actions : {1, 3, 9}) {
      for (bool periodic : {false, true}) {
        // Few points per dimension, so that rows often have their own state among the corners.
        const auto s = random_stencil(rng, dims, actions, 0.1, 3, periodic);
        check_self_against_reference(s.view(), actions, 0.95,
                                     random_vector(rng, s.rows(), -20, 20));
      }
    }
  }
}

TEST_CASE("the split9 self Jacobi body equals the reference bitwise on any thread count",
          "[kernel][self][stencil]") {
  std::mt19937_64 rng(71);
  for (std::size_t dims = 3; dims <= 6; ++dims) {
    const auto s = random_stencil(rng, dims, 9, dims == 4 ? 0.1 : 0.0, 3);
    if (!fuzzyq::test::split9_sweeps(s.view(), 9)) return;
    const auto theta = random_vector(rng, s.rows(), -20, 20);
    const double scale = fuzzyq::test::max_abs(theta);
    std::vector<double> want(s.rows());
    fuzzyq::kernels::jacobi_sweep_reference(s.view(), 9, 0.95, theta, want, RowRule::self);
    std::vector<double> split(s.rows());
    fuzzyq::kernels::to_theta_layout(ThetaLayout::split9, 9, theta, split);
    for (int threads : {1, 2, 4}) {
      std::vector<double> next(s.rows()), back(s.rows());
      tbb::task_arena(threads).execute([&] {
        fuzzyq::kernels::jacobi_sweep(s.view(), 9, 0.95, split, next, ThetaLayout::split9,
                                      RowRule::self);
      });
      fuzzyq::kernels::from_theta_layout(ThetaLayout::split9, 9, next, back);
      REQUIRE(back == want);
    }
    auto gs_ref = theta;
    fuzzyq::kernels::gauss_seidel_sweep_reference(s.view(), 9, 0.95, gs_ref, {}, RowRule::self);
    auto gs = split;
    fuzzyq::kernels::gauss_seidel_sweep(s.view(), 9, 0.95, gs, ThetaLayout::split9, {},
                                        RowRule::self);
    std::vector<double> back(s.rows());
    fuzzyq::kernels::from_theta_layout(ThetaLayout::split9, 9, gs, back);
    for (std::size_t r = 0; r < s.rows(); ++r)
      REQUIRE(back[r] == Approx(gs_ref[r]).margin(1e-10 * scale));
  }
}

TEST_CASE("a rewarded self-loop is solved in one sweep", "[theory][self]") {
  // One state, one action, mapping onto itself with reward 1: the paper's deltas are gamma^(k-1),
  // so it needs 1 + log(delta) / log(gamma) sweeps (685 here); the self rule one, to
  // 1 / (1 - gamma).
  const fuzzyq::TransitionTable t(1, 1, {0, 1}, {0}, {1.0}, {1.0}, {0});
  const std::vector<double> zero{0.0};
  CHECK(self_map(t, 0.98, zero)[0] == Approx(50.0).epsilon(1e-15));
  const auto paper = fuzzyq::solve(t, Variant::parallel, {0.98, 1e-6, 100000, 1});
  const auto self = fuzzyq::solve(t, Variant::parallel_self, {0.98, 1e-6, 100000, 1});
  CHECK(paper.iterations == 685);
  CHECK(self.iterations == 2);  // the second sweep sees delta 0
  CHECK(self.theta[0] == Approx(50.0).epsilon(1e-15));
}

TEST_CASE("the self maps are monotone gamma-contractions with the paper's fixed point",
          "[theory][self]") {
  std::mt19937_64 rng(72);
  std::uniform_real_distribution<double> g(0.0, 0.999);
  for (int trial = 0; trial < 200; ++trial) {
    const auto t = random_self_table(rng, trial);
    const double gamma = g(rng);
    const auto a = random_vector(rng, t.rows(), -100, 100);
    const auto b = random_vector(rng, t.rows(), -100, 100);
    const double dist = max_abs_diff(a, b);
    CHECK(max_abs_diff(self_map(t, gamma, a), self_map(t, gamma, b)) <=
          gamma * dist * (1 + 1e-12) + 1e-12);
    CHECK(max_abs_diff(serial_self_map(t, gamma, a), serial_self_map(t, gamma, b)) <=
          gamma * dist * (1 + 1e-12) + 1e-12);
    // Monotone: a <= a + bump gives self(a) <= self(a + bump).
    auto hi = a;
    const auto bump = random_vector(rng, t.rows(), 0, 10);
    for (std::size_t i = 0; i < hi.size(); ++i) hi[i] += bump[i];
    const auto slo = self_map(t, gamma, a), shi = self_map(t, gamma, hi);
    for (std::size_t i = 0; i < slo.size(); ++i) REQUIRE(slo[i] <= shi[i] + 1e-12);
  }
  for (int trial = 0; trial < 50; ++trial) {
    const auto t = random_self_table(rng, trial);
    const fuzzyq::SolverOptions tight{0.9, 1e-11, 100000, 2};
    const auto star = fuzzyq::solve(t, Variant::parallel, tight).theta;
    for (Variant v : {Variant::parallel_self, Variant::serial_self}) {
      CHECK(max_abs_diff(fuzzyq::solve(t, v, tight).theta, star) <= 1e-9);
      const auto loose = fuzzyq::solve(t, v, {0.9, 0.05, 100000, 2});
      CHECK(max_abs_diff(loose.theta, star) <= loose.error_bound() + 1e-9);
    }
    // theta* is a fixed point of the self map too.
    CHECK(max_abs_diff(self_map(t, 0.9, star), star) <= 1e-10);
  }
}

TEST_CASE("from theta_0 = 0 the self rule stays between the paper's iterate and theta*",
          "[theory][self]") {
  std::mt19937_64 rng(73);
  for (int trial = 0; trial < 100; ++trial) {
    const auto t = random_self_table(rng, trial);  // rewards >= 0
    const double gamma = 0.9;
    const auto star = fuzzyq::solve(t, Variant::parallel, {gamma, 1e-13, 100000, 1}).theta;
    std::vector<double> paper(t.rows(), 0.0), self(t.rows(), 0.0), serial(t.rows(), 0.0);
    for (int k = 0; k < 30; ++k) {
      paper = paper_map(t, gamma, paper);
      self = self_map(t, gamma, self);
      serial = serial_self_map(t, gamma, serial);
      for (std::size_t i = 0; i < paper.size(); ++i) {
        REQUIRE(paper[i] <= self[i] + 1e-12);
        REQUIRE(self[i] <= serial[i] + 1e-12);
        REQUIRE(serial[i] <= star[i] + 1e-9);
      }
      // So after every sweep the self iterate is at least as close to theta*. (Not that it
      // stops sooner: the stop is on delta, and a closer iterate can take larger steps.)
      REQUIRE(max_abs_diff(self, star) <= max_abs_diff(paper, star) + 1e-9);
    }
  }
}

TEST_CASE("on the paper's problem the self variants need far fewer sweeps, to the same theta*",
          "[regression][self]") {
  const auto p = fuzzyq::navigation_uniform_problem();
  const auto m = fuzzyq::compile_model(p);
  const fuzzyq::SolverOptions paper;
  const auto par = fuzzyq::solve(m, Variant::parallel, paper);
  const auto ps = fuzzyq::solve(m, Variant::parallel_self, paper);
  const auto ss = fuzzyq::solve(m, Variant::serial_self, paper);
  CHECK(par.iterations == 343);
  CHECK(ps.iterations == 106);
  CHECK(ss.iterations == 62);
  CHECK(max_abs_diff(ps.theta, par.theta) <= ps.error_bound() + par.error_bound());
  CHECK(max_abs_diff(ss.theta, par.theta) <= ss.error_bound() + par.error_bound());
}
