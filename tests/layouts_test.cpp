// SPDX-License-Identifier: MIT
// The three layouts of one problem solve to the same theta, and the paper's counts hold in each.
#include <catch2/catch.hpp>

#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/problems/registry.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "random_problem.hpp"

using fuzzyq::Layout;
using fuzzyq::Variant;

namespace {
fuzzyq::CompiledModel compile(const fuzzyq::Problem& p, Layout layout) {
  fuzzyq::CompileOptions o;
  o.layout = layout;
  return fuzzyq::compile_model(p, o);
}
}  // namespace

TEST_CASE("the paper's counts, 343 and 339, hold in every layout", "[regression][stencil]") {
  const auto p = fuzzyq::navigation_uniform_problem();
  const fuzzyq::SolverOptions paper;
  const auto reference = fuzzyq::solve(compile(p, Layout::csr), Variant::parallel, paper).theta;
  for (Layout layout : {Layout::csr, Layout::csr_float, Layout::stencil}) {
    INFO("layout " << to_string(layout));
    const auto m = compile(p, layout);
    CHECK(m.layout() == layout);
    const auto par = fuzzyq::solve(m, Variant::parallel, paper);
    const auto ser = fuzzyq::solve(m, Variant::serial, paper);
    CHECK(par.iterations == 343);
    CHECK(ser.iterations == 339);
    // Float weights carry about 1e-7 relative error per membership; the others are rounding only.
    const double tol =
        (layout == Layout::csr_float ? 1e-5 : 1e-9) * fuzzyq::test::max_abs(reference);
    CHECK(fuzzyq::test::max_abs_diff(par.theta, reference) <= tol);
  }
}

TEST_CASE("stencil and CSR give the same theta within 1e-6 relative on a uniform grid",
          "[regression][stencil]") {
  const auto p = fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {13, 13, 5, 5});
  const fuzzyq::SolverOptions o{0.95, 1e-8, 5000, 2};
  for (Variant v : {Variant::parallel, Variant::serial}) {
    const auto csr = fuzzyq::solve(compile(p, Layout::csr), v, o);
    const auto stencil = fuzzyq::solve(compile(p, Layout::stencil), v, o);
    REQUIRE(csr.converged());
    REQUIRE(stencil.converged());
    CHECK(fuzzyq::test::max_abs_diff(csr.theta, stencil.theta) <=
          1e-6 * fuzzyq::test::max_abs(csr.theta));
  }
}

TEST_CASE("the stencil is chosen automatically and is the smallest layout", "[compiler][stencil]") {
  const auto p = fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {11, 11, 5, 5});
  CHECK(fuzzyq::auto_layout(p) == Layout::stencil);
  const auto stencil = fuzzyq::compile_model(p);
  CHECK(stencil.layout() == Layout::stencil);
  CHECK(stencil.bytes() <= 45 * stencil.rows());
  const auto csr = compile(p, Layout::csr);
  const auto csr_float = compile(p, Layout::csr_float);
  CHECK(stencil.bytes() * 3 < csr.bytes());
  CHECK(csr_float.bytes() < csr.bytes());
  for (Layout layout : {Layout::csr, Layout::csr_float, Layout::stencil}) {
    const auto estimate = fuzzyq::estimate_memory(p, layout);
    CHECK(compile(p, layout).bytes() <= estimate.table_bytes);
  }
}

TEST_CASE("a uniform grid spans the model's bounds", "[problem]") {
  const auto p = fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {41, 41, 21, 21});
  CHECK(p.partition.size() == 741321);
  CHECK(p.partition.dim(0).centers().front() == -5.0);
  CHECK(p.partition.dim(3).centers().back() == 2.0);
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {5, 5, 5}),
                    Contains("4 state dimensions but the grid gives 3"));
  CHECK_THROWS_WITH(fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {5, 1, 5, 5}),
                    Contains("grid count 1 for dimension 1"));
}

TEST_CASE("terminal transitions have value rho alone in every layout and variant",
          "[regression][terminal]") {
  // The car on the hill: every exit from |p| <= 1, |s| <= 3 is terminal (+1 on the right at an
  // admissible speed, -1 otherwise), the toolbox's term = 'zero'.
  const auto p = fuzzyq::make_problem("car-on-hill");
  const fuzzyq::SolverOptions o{0.95, 1e-6, 2000, 2};
  const auto samples = fuzzyq::sample_model(p);
  REQUIRE(samples.any_terminal);
  std::vector<double> reference;
  double reference_bound = 0.0;
  for (Layout layout : {Layout::csr, Layout::csr_float, Layout::stencil}) {
    const auto m = compile(p, layout);
    for (Variant v : {Variant::parallel, Variant::serial}) {
      INFO("layout " << to_string(layout) << ", " << to_string(v));
      const auto r = fuzzyq::solve(m, v, o);
      REQUIRE(r.converged());
      std::size_t terminal_rows = 0;
      for (std::size_t row = 0; row < samples.rows(); ++row) {
        if (samples.terminal[row] == 0) continue;
        ++terminal_rows;
        CHECK(r.theta[row] == samples.reward[row]);
        CHECK((r.theta[row] == 1.0 || r.theta[row] == -1.0));
      }
      CHECK(terminal_rows > 20);
      // Everything else is rho + gamma * (values in [-1, 1]): |theta| <= 1 throughout.
      CHECK(fuzzyq::test::max_abs(r.theta) <= 1.0);
      // Each is within its a-posteriori bound of theta* (float weights add about 1e-7).
      if (reference.empty()) {
        reference = r.theta;
        reference_bound = r.error_bound();
      }
      CHECK(fuzzyq::test::max_abs_diff(r.theta, reference) <=
            reference_bound + r.error_bound() + 1e-6);
    }
  }
}

TEST_CASE("the stencil layout handles a periodic dimension by itself", "[regression][periodic]") {
  auto def = fuzzyq::builtin_definition("pendulum-swingup");
  const double pi = 3.141592653589793;
  std::vector<double> angle = fuzzyq::linspace(-pi, pi, 21);
  angle.pop_back();
  def.problem.partition = fuzzyq::ProductPartition(
      {fuzzyq::TriangularPartition::periodic(angle, 2 * pi), def.problem.partition.dim(1)});
  const auto stencil = compile(def.problem, Layout::stencil);
  const auto& table = std::get<fuzzyq::StencilTable>(stencil.table());
  // Next states between the last angle center (0.9 pi) and pi interpolate across the seam.
  REQUIRE_FALSE(table.wrap().empty());
  const auto seam_rows = std::count_if(table.wrap().begin(), table.wrap().end(),
                                       [](std::uint8_t w) { return w != 0; });
  CHECK(seam_rows > 0);
  const auto csr = compile(def.problem, Layout::csr);
  for (Variant v : {Variant::parallel, Variant::serial}) {
    const auto a = fuzzyq::solve(stencil, v, def.options);
    const auto b = fuzzyq::solve(csr, v, def.options);
    CHECK(a.iterations == b.iterations);
    CHECK(fuzzyq::test::max_abs_diff(a.theta, b.theta) <= 1e-9 * fuzzyq::test::max_abs(b.theta));
  }
}

TEST_CASE("the toolbox's twin centers at -pi and +pi are a periodic grid in disguise",
          "[regression][periodic]") {
  // The pendulum wraps every next angle into [-pi, pi), so on the toolbox's clamped grid the
  // centers at -pi and +pi have the same transitions and, in Jacobi sweeps from theta_0 = 0, the
  // same values; removing the twin gives the periodic grid, whose theta is the same.
  const auto clamped = fuzzyq::builtin_definition("pendulum-swingup");
  const double pi = 3.141592653589793;
  std::vector<double> angle = fuzzyq::linspace(-pi, pi, 21);
  angle.pop_back();
  fuzzyq::Problem periodic = clamped.problem;
  periodic.partition = fuzzyq::ProductPartition(
      {fuzzyq::TriangularPartition::periodic(angle, 2 * pi), clamped.problem.partition.dim(1)});
  const auto a =
      fuzzyq::solve(compile(clamped.problem, Layout::stencil), Variant::parallel, clamped.options);
  const auto b =
      fuzzyq::solve(compile(periodic, Layout::stencil), Variant::parallel, clamped.options);
  CHECK(a.iterations == b.iterations);
  const std::size_t per_angle = 21 * 3;  // velocity centers x actions
  const double scale = fuzzyq::test::max_abs(a.theta);
  for (std::size_t r = 0; r < 20 * per_angle; ++r)
    REQUIRE(b.theta[r] == Approx(a.theta[r]).margin(1e-13 * scale));
  for (std::size_t r = 0; r < per_angle; ++r)
    REQUIRE(a.theta[20 * per_angle + r] == Approx(a.theta[r]).margin(1e-13 * scale));
}
