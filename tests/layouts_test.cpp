// SPDX-License-Identifier: MIT
// The three layouts of one problem solve to the same theta, and the paper's counts hold in each.
#include <catch2/catch.hpp>

#include "fuzzyq/problems/navigation.hpp"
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
