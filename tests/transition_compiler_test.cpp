// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "batched_model.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace {

fuzzyq::CompileOptions threads_only(int threads) {
  fuzzyq::CompileOptions o;
  o.threads = threads;
  return o;
}

void check_rows(const fuzzyq::Problem& p, const fuzzyq::TransitionTable& t) {
  REQUIRE(t.rows() == p.partition.size() * p.actions.size());
  std::vector<double> next(p.partition.dims());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::size_t begin = t.row_ptr()[r], end = t.row_ptr()[r + 1];
    REQUIRE(end > begin);
    REQUIRE(end - begin <= p.partition.max_nonzeros());
    double sum = 0.0;
    std::vector<double> mean(p.partition.dims(), 0.0);
    for (std::size_t k = begin; k < end; ++k) {
      CHECK(t.weight()[k] > 0.0);
      sum += t.weight()[k];
      const auto c = p.partition.center(static_cast<std::size_t>(t.col()[k]));
      for (std::size_t d = 0; d < c.size(); ++d) mean[d] += t.weight()[k] * c[d];
    }
    CHECK(sum == Approx(1.0).margin(1e-14));
    // Triangular partitions reproduce affine functions, so the membership-weighted centers are the
    // next state itself: the row really encodes f(x_i, u_j).
    p.model->step(p.partition.center(r / p.actions.size()), p.actions.action(r % p.actions.size()),
                  next);
    for (std::size_t d = 0; d < next.size(); ++d) CHECK(mean[d] == Approx(next[d]).margin(1e-12));
  }
}

}  // namespace

TEST_CASE("compiled CSR rows sum to 1 and encode the next state", "[compiler]") {
  const auto uniform = fuzzyq::navigation_uniform_problem();
  check_rows(uniform, fuzzyq::compile_transitions(uniform));
  const auto varying = fuzzyq::navigation_varying_problem();
  check_rows(varying, fuzzyq::compile_transitions(varying));
}

TEST_CASE("the compiled table does not depend on the thread count", "[compiler]") {
  const auto p = fuzzyq::navigation_varying_problem();
  fuzzyq::CompileOptions options;
  options.threads = 1;
  const auto one = fuzzyq::compile_transitions(p, options);
  for (int threads : {2, 4}) {
    options.threads = threads;
    const auto many = fuzzyq::compile_transitions(p, options);
    CHECK(many.row_ptr() == one.row_ptr());
    CHECK(many.col() == one.col());
    CHECK(many.weight() == one.weight());
    CHECK(many.reward() == one.reward());
    CHECK(many.terminal() == one.terminal());
  }
}

TEST_CASE("compile progress reaches the total", "[compiler]") {
  const auto p = fuzzyq::navigation_uniform_problem();
  std::size_t last = 0, total = 0;
  fuzzyq::CompileOptions options;
  options.on_progress = [&](const fuzzyq::CompileProgress& pr) {
    last = pr.rows_done;
    total = pr.rows_total;
  };
  const auto t = fuzzyq::compile_transitions(p, options);
  CHECK(total == t.rows());
  CHECK(last == t.rows());
}

TEST_CASE("a malformed transition table is refused", "[compiler]") {
  using Catch::Matchers::Contains;
  // 1 state x 1 action, one entry pointing at state 3 of 1.
  CHECK_THROWS_WITH(fuzzyq::TransitionTable(1, 1, {0, 1}, {3}, {1.0}, {0.0}, {0}),
                    Contains("names state 3 of 1"));
  CHECK_THROWS_WITH(fuzzyq::TransitionTable(1, 1, {0, 1}, {0}, {1.0}, {NAN}, {0}),
                    Contains("row 0 has reward nan"));
  CHECK_THROWS_WITH(fuzzyq::TransitionTable(2, 1, {0, 1}, {0}, {1.0}, {0.0}, {0}),
                    Contains("sizes disagree"));
  // Weights are memberships: >= 0, summing to 1 (empty only for a terminal row); flags 0 or 1.
  CHECK_THROWS_WITH(
      fuzzyq::TransitionTable(2, 1, {0, 2, 3}, {0, 1, 1}, {1.5, -0.5, 1.0}, {0.0, 0.0}, {0, 0}),
      Contains("entry 1 has weight -0.5"));
  CHECK_THROWS_WITH(
      fuzzyq::TransitionTable(2, 1, {0, 2, 3}, {0, 1, 1}, {1.0, 1.0, 1.0}, {0.0, 0.0}, {0, 0}),
      Contains("row 0: its weights sum to 2"));
  CHECK_THROWS_WITH(fuzzyq::TransitionTable(2, 1, {0, 1, 1}, {0}, {1.0}, {0.0, 0.0}, {0, 0}),
                    Contains("row 1: its weights sum to 0"));
  CHECK_THROWS_WITH(fuzzyq::TransitionTable(1, 1, {0, 1}, {0}, {1.0}, {0.0}, {2}),
                    Contains("terminal flag 2 (0 or 1)"));
  CHECK_NOTHROW(fuzzyq::TransitionTable(2, 1, {0, 1, 1}, {0}, {1.0}, {0.0, 0.0}, {0, 1}));
  CHECK_NOTHROW(fuzzyq::TransitionTable(1, 1, {0, 2}, {0, 0}, {0.5, 0.5 + 1e-12}, {0.0}, {0}));
}

TEST_CASE("a model of expensive calls is called once per block, and compiles the same table",
          "[compiler]") {
  const fuzzyq::Problem p = fuzzyq::navigation_uniform_problem();
  auto batched = std::make_shared<fuzzyq::testing::BatchedModel>(p.model, 1000);
  fuzzyq::Problem q = p;
  q.model = batched;
  const std::size_t rows = p.partition.size() * p.actions.size();
  const auto expected = fuzzyq::compile_transitions(p, threads_only(1));
  for (int threads : {1, 2}) {
    const auto before = batched->sizes().size();
    const auto table = fuzzyq::compile_transitions(q, threads_only(threads));
    CHECK(table.col() == expected.col());
    CHECK(table.weight() == expected.weight());
    CHECK(table.reward() == expected.reward());
    const auto all = batched->sizes();
    const std::vector<std::size_t> sizes(all.begin() + static_cast<long>(before), all.end());
    std::size_t sum = 0;
    for (std::size_t n : sizes) {
      CHECK(n <= 1000);
      sum += n;
    }
    CHECK(sum == rows);
    // Blocks of at least half the batch, but the last of each range.
    CHECK(sizes.size() <= 2 * rows / 1000 + 2 * static_cast<std::size_t>(threads));
  }
  // A block the model refuses is named by its rows, states and first center.
  batched->fail(true);
  // (How TBB splits the rows decides the block's length: about 820 of them here.)
  CHECK_THROWS_WITH(fuzzyq::compile_transitions(q, threads_only(1)),
                    Catch::Matchers::Matches("model 'navigation-uniform' failed on the ([0-9]+) "
                                             "samples of rows 0 to [0-9]+ \\(states 0 to [0-9]+; "
                                             "the first is center \\[-5, -5, -2, -2\\] with "
                                             "action 0\\): refused by the test"));
}

namespace {

// x' = x + shift on [0, 1] (centres 0, 0.5, 1), one action: a shift of 0.5 sends the last centre
// to 1.5, outside; `extra` goes into [model].
fuzzyq::ProblemDefinition shifted(const std::string& extra, const std::string& state = "") {
  return fuzzyq::parse_problem_file(
      "[model]\nkind = \"map\"\nsample_time = 1\nnext = [\"x + 0.5\"]\nreward = \"x\"\n"
      "max_abs_reward = 1\n" +
          extra + "\n[[state]]\nname = \"x\"\nbounds = [0, 1]\nlinspace = 3\n" + state +
          "\n[[action]]\nname = \"u\"\nvalues = [0]\n",
      "shifted.toml");
}

}  // namespace

TEST_CASE("next states outside the bounds are counted and reported as the problem asks",
          "[compiler][bounds]") {
  std::vector<std::string> warnings;
  fuzzyq::CompileOptions o;
  o.on_warning = [&](const std::string& w) { warnings.push_back(w); };
  SECTION("a warning by default, with the count and the first sample") {
    (void)fuzzyq::compile_model(shifted("").problem, o);
    REQUIRE(warnings.size() == 1);
    CHECK_THAT(warnings[0], Catch::Contains("1 of 3 next states") &&
                                Catch::Contains("state 2 (center [1])") &&
                                Catch::Contains("x = 1.5 is above its bound 1"));
  }
  SECTION("an error when the file or the options say so") {
    CHECK_THROWS_AS(fuzzyq::compile_model(shifted("out_of_bounds = \"error\"").problem, o),
                    fuzzyq::InputError);
    o.strict_bounds = true;
    CHECK_THROWS_WITH(fuzzyq::compile_model(shifted("").problem, o),
                      Catch::Contains("1 of 3 next states"));
    CHECK(warnings.empty());
  }
  SECTION("nothing when the problem ignores it, or none leaves") {
    (void)fuzzyq::compile_model(shifted("out_of_bounds = \"ignore\"").problem, o);
    (void)fuzzyq::compile_model(shifted("", "after_step = \"clip\"\n").problem, o);
    CHECK(warnings.empty());
  }
  SECTION("a periodic dimension wraps: nothing leaves it") {
    (void)fuzzyq::compile_model(shifted("", "periodic = true\n").problem, o);
    CHECK(warnings.empty());
  }
  SECTION("a terminal next state is not a state of the table") {
    (void)fuzzyq::compile_model(shifted("terminal = \"next_x > 1\"").problem, o);
    CHECK(warnings.empty());
  }
  SECTION("the setting survives the resolved problem file, and a bad one is named") {
    const auto def = shifted("out_of_bounds = \"error\"");
    CHECK(fuzzyq::parse_problem_file(fuzzyq::to_problem_file(def), "again").problem.out_of_bounds ==
          fuzzyq::OutOfBounds::error);
    CHECK_THROWS_WITH(shifted("out_of_bounds = \"loud\""),
                      Catch::Contains("model.out_of_bounds") && Catch::Contains("loud"));
  }
}
