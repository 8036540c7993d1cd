// SPDX-License-Identifier: MIT
// ode45 as GNU Octave's: its next states against Octave's own (tests/data/ode45_hiv_octave.csv,
// written by tools/octave/ode45_reference.m under Octave 7.3), bit for bit, through a problem file;
// and the properties that hold whatever the reference: batching changes no bit, the error shrinks
// with the tolerance, bad settings are refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/ode45.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/text_file.hpp"

using namespace fuzzyq;

namespace {

struct OctaveRow {
  std::string settings;
  std::vector<double> x, u, next;
};

std::vector<OctaveRow> octave_rows() {
  std::ifstream in(std::string(FUZZYQ_TESTS_DIR) + "/data/ode45_hiv_octave.csv");
  REQUIRE(in);
  std::vector<OctaveRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    OctaveRow r;
    std::getline(s, r.settings, ',');
    std::vector<double> v;
    for (std::string cell; std::getline(s, cell, ',');) v.push_back(std::stod(cell));
    REQUIRE(v.size() == 14);
    r.x.assign(v.begin(), v.begin() + 6);
    r.u.assign(v.begin() + 6, v.begin() + 8);
    r.next.assign(v.begin() + 8, v.end());
    rows.push_back(r);
  }
  return rows;
}

// The HIV problem file with the [model] settings each reference line names, as odeset gave them.
ProblemDefinition hiv_with(const std::string& settings) {
  std::string text = read_text_file(std::string(FUZZYQ_PROBLEMS_DIR) + "/hiv-therapy.toml", 1 << 20,
                                    "the HIV problem file");
  const std::map<std::string, std::string> keys = {
      {"defaults", ""},
      {"outputs2", "outputs = 2\n"},
      {"tuned",
       "rel_tol = 1e-6\nabs_tol = 1e-9\nmax_step = 0.2\ninitial_step = 0.01\nnorm_control = "
       "true\n"}};
  const std::string marker = "integrator = \"ode45\"";
  const auto at = text.find(marker);
  REQUIRE(at != std::string::npos);
  text.insert(text.find('\n', at) + 1, keys.at(settings));
  return parse_problem_file(text, "hiv-therapy.toml (" + settings + ")");
}

}  // namespace

TEST_CASE("ode45 reproduces Octave's ode45 next states bit for bit", "[ode45]") {
  const std::vector<OctaveRow> rows = octave_rows();
  REQUIRE(rows.size() == 144);
  std::map<std::string, ProblemDefinition> problems;
  for (const char* s : {"defaults", "outputs2", "tuned"}) problems.emplace(s, hiv_with(s));
  std::size_t equal = 0;
  for (const OctaveRow& r : rows) {
    const Model& model = *problems.at(r.settings).problem.model;
    std::vector<double> next(6);
    (void)model.step(r.x, r.u, next);
    for (std::size_t k = 0; k < 6; ++k) {
      // The file clips below at zero after the step; Octave's state is before it.
      const double want = std::max(r.next[k], 0.0);
      INFO(r.settings << " state " << r.x[0] << ",... action " << r.u[0] << "," << r.u[1]
                      << " component " << k);
      CHECK(next[k] == want);
      equal += next[k] == want ? 1 : 0;
    }
  }
  CHECK(equal == rows.size() * 6);
}

TEST_CASE("ode45 gives every row the bits it gets alone, however the rows are batched", "[ode45]") {
  // x' = (-x0 x1, x0 - x1^3): nonlinear, so that each row takes its own steps.
  const BatchRhs f = [](std::span<const double> x, std::span<double> dx,
                        std::span<const std::size_t> rows) {
    for (std::size_t r = 0; r < rows.size(); ++r) {
      dx[2 * r] = -x[2 * r] * x[2 * r + 1];
      dx[2 * r + 1] = x[2 * r] - x[2 * r + 1] * x[2 * r + 1] * x[2 * r + 1];
    }
  };
  std::vector<double> starts = {1.0, 0.5, -2.0, 1.5, 0.1, -0.3, 3.0, 2.0};
  for (std::size_t outputs : {std::size_t{1}, std::size_t{4}}) {
    Ode45Options o;
    o.outputs = outputs;
    std::vector<double> batch = starts;
    ode45(f, batch, 2, 1.5, o);
    for (std::size_t r = 0; r < 4; ++r) {
      std::vector<double> alone(starts.begin() + 2 * r, starts.begin() + 2 * r + 2);
      ode45(f, alone, 2, 1.5, o);
      CHECK(alone[0] == batch[2 * r]);
      CHECK(alone[1] == batch[2 * r + 1]);
    }
  }
}

TEST_CASE("ode45's error follows its tolerance on x' = -x", "[ode45]") {
  const BatchRhs f = [](std::span<const double> x, std::span<double> dx,
                        std::span<const std::size_t>) { dx[0] = -x[0]; };
  double previous = 1.0;
  for (double tol : {1e-3, 1e-6, 1e-9}) {
    Ode45Options o;
    o.rel_tol = tol;
    o.abs_tol = tol * 1e-3;
    std::vector<double> x = {1.0};
    ode45(f, x, 1, 2.0, o);
    const double error = std::abs(x[0] - std::exp(-2.0));
    CHECK(error < 10 * tol);
    CHECK(error < previous);
    previous = error;
  }
}

TEST_CASE("ode45 refuses settings it cannot honour and dynamics it cannot follow", "[ode45]") {
  const BatchRhs decay = [](std::span<const double> x, std::span<double> dx,
                            std::span<const std::size_t>) { dx[0] = -x[0]; };
  std::vector<double> x = {1.0};
  Ode45Options o;
  o.rel_tol = 1e-20;
  CHECK_THROWS_AS(ode45(decay, x, 1, 1.0, o), std::invalid_argument);
  o = {};
  o.max_step = -1.0;
  CHECK_THROWS_AS(ode45(decay, x, 1, 1.0, o), std::invalid_argument);
  o = {};
  o.outputs = 0;
  CHECK_THROWS_AS(ode45(decay, x, 1, 1.0, o), std::invalid_argument);
  CHECK_THROWS_AS(ode45(decay, x, 1, -1.0, {}), std::invalid_argument);
  // x' = x^2 from 1 blows up at t = 1: the step shrinks below eps before the end.
  const BatchRhs blowup = [](std::span<const double> y, std::span<double> dy,
                             std::span<const std::size_t>) { dy[0] = y[0] * y[0]; };
  std::vector<double> y = {1.0};
  CHECK_THROWS_AS(ode45(blowup, y, 1, 2.0, {}), NumericalFailure);
}

TEST_CASE("a problem file's ode45 settings are checked where they are written", "[ode45]") {
  const std::string base = read_text_file(std::string(FUZZYQ_PROBLEMS_DIR) + "/hiv-therapy.toml",
                                          1 << 20, "the HIV problem file");
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  CHECK_THROWS_WITH(
      parse_problem_file(with("integrator = \"ode45\"", "integrator = \"ode45\"\nmax_step = 0"),
                         "f.toml"),
      Catch::Contains("model.max_step") && Catch::Contains("positive"));
  CHECK_THROWS_WITH(
      parse_problem_file(
          with("integrator = \"ode45\"", "integrator = \"rk4\"\nnorm_control = true"), "f.toml"),
      Catch::Contains("ode45"));
  CHECK_THROWS_WITH(
      parse_problem_file(with("after_step = \"clip_below\"", "after_step = \"clip-below\""),
                         "f.toml"),
      Catch::Contains("clip_below"));
  // Written back as a problem file, the settings come back.
  const ProblemDefinition tuned = parse_problem_file(
      with("integrator = \"ode45\"", "integrator = \"ode45\"\nmax_step = 0.25\noutputs = 3"),
      "f.toml");
  const std::string text = to_problem_file(tuned);
  CHECK_THAT(text, Catch::Contains("max_step = 0.25") && Catch::Contains("outputs = 3") &&
                       Catch::Contains("clip_below"));
  CHECK(parse_problem_file(text, "again").problem.model->definition() ==
        tuned.problem.model->definition());
}
