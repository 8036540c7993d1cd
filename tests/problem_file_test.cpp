// SPDX-License-Identifier: MIT
// Problem files: the shipped ones rebuild the built-in problems exactly, the resolved file of any
// problem rebuilds it, and every mistake is refused with the file, the key and the value.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/integrators.hpp"
#include "fuzzyq/problems/expression_model.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/problems/registry.hpp"
#include "fuzzyq/solution_files.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "random_problem.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const fs::path kProblems = FUZZYQ_PROBLEMS_DIR;

fuzzyq::ProblemDefinition parse(const std::string& text) {
  return fuzzyq::parse_problem_file(text, "test.toml");
}

std::vector<double> solve_theta(const fuzzyq::Problem& p, fuzzyq::Variant v,
                                const fuzzyq::SolverOptions& o) {
  return fuzzyq::solve(fuzzyq::compile_model(p), v, o).theta;
}

// A small valid file of each kind, for the mistakes below to break one line of.
const std::string kBuiltin = R"toml(
[model]
name = "car-on-hill"
[model.parameters]
mass = 1.0

[[state]]
name = "position"
bounds = [-1, 1]
linspace = 5

[[state]]
name = "speed"
centers = [-3, -1, 0, 1, 3]

[[action]]
values = [-4, 4]

[solver]
gamma = 0.9
)toml";

const std::string kExpression = R"toml(
[model]
kind = "ode"
sample_time = 0.1
derivatives = ["v", "u - c*v"]
reward = "-(x*x + v*v)"
max_abs_reward = 10

[model.constants]
c = 0.5

[[state]]
name = "x"
bounds = [-1, 1]
after_step = "clip"
linspace = 5

[[state]]
name = "v"
bounds = [-1, 1]
after_step = "clip"
linspace = 5

[[action]]
name = "u"
values = [-1, 0, 1]
)toml";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("the paper's scenarios as files give the built-in problems' theta exactly",
          "[problem-file][regression]") {
  for (const char* name : {"navigation-uniform", "navigation-varying"}) {
    const auto file = fuzzyq::load_problem_file(kProblems / (std::string(name) + ".toml"));
    const auto builtin = fuzzyq::builtin_definition(name);
    CHECK(file.options.gamma == 0.98);
    CHECK(file.options.delta == 0.01);
    for (auto v : {fuzzyq::Variant::parallel, fuzzyq::Variant::serial}) {
      CHECK(solve_theta(file.problem, v, file.options) ==
            solve_theta(builtin.problem, v, builtin.options));
    }
  }
}

TEST_CASE("every shipped problem file matches its built-in problem or model", "[problem-file]") {
  const auto names = fuzzyq::problem_names();
  for (const auto& entry : fs::directory_iterator(kProblems)) {
    if (entry.path().extension() != ".toml") continue;
    INFO(entry.path().string());
    const auto def = fuzzyq::load_problem_file(entry.path());
    const std::string stem = entry.path().stem().string();
    // A file named after a built-in problem holds its defaults: the same centers and actions.
    if (std::find(names.begin(), names.end(), stem) != names.end()) {
      const auto builtin = fuzzyq::builtin_definition(stem);
      CHECK(def.problem.model->name() == stem);
      CHECK(def.problem.model->parameters() == builtin.problem.model->parameters());
      for (std::size_t k = 0; k < builtin.problem.partition.dims(); ++k)
        CHECK(def.problem.partition.dim(k).centers() == builtin.problem.partition.dim(k).centers());
      CHECK(def.problem.actions.values() == builtin.problem.actions.values());
      CHECK(def.options.gamma == builtin.options.gamma);
      CHECK(def.options.delta == builtin.options.delta);
    }
  }
}

TEST_CASE("the pendulum written as expressions gives the built-in pendulum's theta",
          "[problem-file][expression]") {
  const auto expr = fuzzyq::load_problem_file(kProblems / "pendulum-swingup-expr.toml");
  const auto builtin = fuzzyq::builtin_definition("pendulum-swingup");
  REQUIRE(dynamic_cast<const fuzzyq::ExpressionModel*>(expr.problem.model.get()) != nullptr);
  // Transitions first: the same from every center under every action.
  const auto a = fuzzyq::sample_model(expr.problem);
  const auto b = fuzzyq::sample_model(builtin.problem);
  CHECK(fuzzyq::test::max_abs_diff(a.next, b.next) <= 1e-12);
  CHECK(fuzzyq::test::max_abs_diff(a.reward, b.reward) <= 1e-12);
  for (auto v : {fuzzyq::Variant::parallel, fuzzyq::Variant::serial}) {
    const auto te = fuzzyq::solve(fuzzyq::compile_model(expr.problem), v, expr.options);
    const auto tb = fuzzyq::solve(fuzzyq::compile_model(builtin.problem), v, builtin.options);
    CHECK(te.iterations == tb.iterations);
    CHECK(fuzzyq::test::max_abs_diff(te.theta, tb.theta) <= 1e-9);
  }
  CHECK(expr.problem.model->has_goal());
  CHECK(expr.problem.model->in_goal(std::vector<double>{0.05, 0.1}));
  CHECK_FALSE(expr.problem.model->in_goal(std::vector<double>{0.5, 0.1}));
}

TEST_CASE("a map model's next state, terminal and next-state reward",
          "[problem-file][expression]") {
  const auto def = fuzzyq::load_problem_file(kProblems / ".." / "tests" / "data" / "walk.toml");
  const auto& m = *def.problem.model;
  double next[1];
  const double x[1] = {2.0}, right[1] = {1.0}, left[1] = {-1.0};
  auto o = m.step(x, right, next);
  CHECK(next[0] == 3.0);
  CHECK(o.reward == 1.0);
  CHECK(o.terminal);
  o = m.step(x, left, next);
  CHECK(next[0] == 1.0);
  CHECK(o.reward == 0.0);
  CHECK_FALSE(o.terminal);
  // Solved: from the right end, step right at once (1); the value there is rho alone.
  const auto r =
      fuzzyq::solve(fuzzyq::compile_model(def.problem), fuzzyq::Variant::serial, {0.9, 1e-9, 1000});
  CHECK(r.theta[4 * 2 + 1] == 1.0);
  CHECK(r.theta[0 * 2 + 0] == -1.0);
}

TEST_CASE("a dopri5 expression model steps as the library's Dormand-Prince, the same every time",
          "[problem-file][expression]") {
  // The van der Pol oscillator: the step must be the library call on exactly these 2 states.
  const auto def = parse(replaced(
      replaced(kExpression, "sample_time = 0.1", "sample_time = 0.1\nintegrator = \"dopri5\""),
      "\"u - c*v\"", "\"c*(1 - x*x)*v - x + u\""));
  const auto& m = *def.problem.model;
  const double x[2] = {0.7, -0.4}, u[1] = {1.0};
  double next[2];
  m.step(x, u, next);
  double want[2] = {0.7, -0.4};
  fuzzyq::dormand_prince(
      [](std::span<const double> y, std::span<double> dy) {
        dy[0] = y[1];
        dy[1] = 0.5 * (1 - y[0] * y[0]) * y[1] - y[0] + 1.0;
      },
      std::span<double>(want), 0.1, 1e-3, 1e-6);  // ode45's defaults
  CHECK(next[0] == Approx(want[0]).epsilon(1e-12));
  CHECK(next[1] == Approx(want[1]).epsilon(1e-12));
  // Compiled eight times: the same table, bit for bit.
  const auto t0 = fuzzyq::compile_transitions(def.problem);
  for (int k = 0; k < 7; ++k) {
    const auto t = fuzzyq::compile_transitions(def.problem);
    REQUIRE(t.weight() == t0.weight());
    REQUIRE(t.col() == t0.col());
    REQUIRE(t.reward() == t0.reward());
  }
}

TEST_CASE("the resolved problem file rebuilds the problem bit for bit", "[problem-file]") {
  std::vector<fuzzyq::ProblemDefinition> defs;
  for (const auto& name : fuzzyq::problem_names()) defs.push_back(fuzzyq::builtin_definition(name));
  defs.push_back(fuzzyq::load_problem_file(kProblems / "pendulum-swingup-expr.toml"));
  defs.push_back(fuzzyq::load_problem_file(kProblems / "pendulum-swingup-periodic.toml"));
  defs.push_back(parse(kBuiltin));
  defs.push_back(parse(kExpression));
  for (const auto& def : defs) {
    INFO(def.problem.name);
    const std::string text = fuzzyq::to_problem_file(def);
    const auto back = fuzzyq::parse_problem_file(text, "resolved.toml");
    const auto& p = def.problem;
    const auto& q = back.problem;
    CHECK(q.model->name() == p.model->name());
    CHECK(q.model->parameters() == p.model->parameters());
    CHECK(q.model->definition() == p.model->definition());
    REQUIRE(q.partition.dims() == p.partition.dims());
    for (std::size_t k = 0; k < p.partition.dims(); ++k) {
      CHECK(q.partition.dim(k).centers() == p.partition.dim(k).centers());
      CHECK(q.partition.dim(k).period() == p.partition.dim(k).period());
    }
    CHECK(q.actions.values() == p.actions.values());
    CHECK(back.options.gamma == def.options.gamma);
    CHECK(back.options.delta == def.options.delta);
    CHECK(back.options.max_iter == def.options.max_iter);
    CHECK(fuzzyq::to_problem_file(back) == text);
  }
}

TEST_CASE("a file-defined model's solution saves and loads, and a changed file is refused",
          "[problem-file][io]") {
  const auto def = parse(kExpression);
  const auto r =
      fuzzyq::solve(fuzzyq::compile_model(def.problem), fuzzyq::Variant::parallel, def.options);
  const fs::path dir = fs::temp_directory_path() / "fuzzyq-problem-file-test" / "expr";
  fs::remove_all(dir);
  fuzzyq::save_solution(dir, def.problem, {r}, fuzzyq::to_problem_file(def));
  // Rebuilt from the solution alone.
  const auto again = fuzzyq::parse_problem_file(fuzzyq::recorded_problem_file(dir), "recorded");
  CHECK(fuzzyq::load_solution(dir, again.problem).result().theta == r.theta);
  // Another constant, another expression: refused with what changed.
  CHECK_THROWS_WITH(
      fuzzyq::load_solution(dir, parse(replaced(kExpression, "c = 0.5", "c = 0.6")).problem),
      Contains("model parameter 'c' is 0.5 there but 0.6"));
  CHECK_THROWS_WITH(
      fuzzyq::load_solution(dir, parse(replaced(kExpression, "u - c*v", "u - c*v*v")).problem),
      Contains("model definition"));
}

TEST_CASE("every mistake in a problem file is refused with the file, the key and the value",
          "[problem-file][validation]") {
  const auto refused = [](const std::string& text, const std::string& what) {
    INFO(what);
    CHECK_THROWS_WITH(parse(text), Contains("problem file 'test.toml'") && Contains(what));
  };
  refused("[model\nname = 1", "not valid TOML");
  refused(kBuiltin + "\nsolver_gamma = 1\n", "solver_gamma: unknown key");
  refused(replaced(kBuiltin, "linspace = 5", "linspace = 5\nlinsapce = 5"),
          "state[0].linsapce: unknown key (known here: name, unit, bounds");
  refused(replaced(kBuiltin, "gamma = 0.9", "gamma = \"high\""),
          "solver.gamma: expected a number, got 'high'");
  refused(replaced(kBuiltin, "gamma = 0.9", "gamma = 1.5"), "gamma = 1.5 is outside [0, 1)");
  refused(
      replaced(kBuiltin, "[-3, -1, 0, 1, 3]", "[-3, 0, -1, 1, 3]"),
      "state[1].centers: centers must be strictly increasing: center 2 = -1 follows center 1 = 0");
  refused(replaced(kBuiltin, "[-3, -1, 0, 1, 3]", "[-3, -1, -1, 1, 3]"),
          "center 2 = -1 follows center 1 = -1");
  refused(replaced(kBuiltin, "[-3, -1, 0, 1, 3]", "[-3, -1, 0, 1, 4]"),
          "state[1].centers: center 4 = 4 lies outside the bounds [-3, 3]");
  refused(replaced(kBuiltin, "bounds = [-1, 1]", "bounds = [1, -1]"),
          "state[0].bounds: expected [lower, upper] with lower < upper, got [1, -1]");
  refused(replaced(kBuiltin, "values = [-4, 4]", "values = []"),
          "action[0].values: the action set is empty");
  refused(replaced(kBuiltin, "values = [-4, 4]", "values = [4, 4]"), "lists the value 4 twice");
  refused(replaced(kBuiltin, "\"car-on-hill\"", "\"car-on-a-hill\""),
          "model.name: unknown problem 'car-on-a-hill' (known: navigation-uniform");
  refused(replaced(kBuiltin, "mass = 1.0", "weight = 1.0"),
          "problem 'car-on-hill' has no parameter 'weight' (known: mass");
  refused(replaced(kBuiltin, "mass = 1.0", "mass = -2"),
          "parameter 'mass' of problem 'car-on-hill' is -2, outside its range");
  refused(replaced(kBuiltin, "mass = 1.0", "mass = \"heavy\""),
          "model.parameters.mass: expected a number, got 'heavy'");
  refused(replaced(kBuiltin, "name = \"speed\"", "name = \"velocity\""),
          "state[1].name: 'velocity', but state 1 of model 'car-on-hill' is 'speed'");
  refused(replaced(kBuiltin, "linspace = 5", "linspace = 5\nafter_step = \"clip\""),
          "state[0].after_step: only an expression model's states have after_step");
  refused(replaced(kBuiltin, "linspace = 5", "linspace = 5\ncenters = [-1, 1]"),
          "state[0]: give only one of centers, linspace and symlog");
  refused(replaced(kBuiltin, "linspace = 5", "linspace = 1"),
          "state[0].linspace: 1 is below the least allowed, 2");
  refused(replaced(kBuiltin, "linspace = 5", "centers = [-1, 0, 1]\nperiodic = true"),
          "center 2 = 1 lies outside the bounds [-1, 1) of the periodic dimension");
  refused(replaced(kBuiltin, "[[state]]\nname = \"speed\"\ncenters = [-3, -1, 0, 1, 3]\n", ""),
          "1 [[state]] sections for a model of 2 states (position, speed)");
  refused("[solver]\ngamma = 0.9\n", "the [model] section is missing");
  // Expression models.
  refused(replaced(kExpression, "\"u - c*v\"", "\"u - c*(v\""),
          "model.derivatives[1]: expression derivatives[1] = \"u - c*(v\" does not parse");
  refused(
      replaced(kExpression, "\"u - c*v\"", "\"u - k*v\""),
      "expression derivatives[1] = \"u - k*v\" names 'k', which is not known there (known: x, v, "
      "u, c");
  refused(replaced(kExpression, "\"-(x*x + v*v)\"", "\"-(x*x + w*v)\""), "names 'w'");
  refused(replaced(kExpression, "[\"v\", \"u - c*v\"]", "[\"v\"]"),
          "model.derivatives: 1 expressions for 2 states (x, v): one per state, in order");
  refused(replaced(kExpression, "kind = \"ode\"", "kind = \"pde\""),
          "model.kind: 'pde' is not one of ode, map");
  refused(replaced(kExpression, "max_abs_reward = 10\n", ""), "needs 'max_abs_reward'");
  refused(replaced(kExpression, "c = 0.5", "c = \"d + 1\""), "constant c = \"d + 1\"");
  refused(
      replaced(kExpression, "after_step = \"clip\"\nlinspace", "after_step = \"fold\"\nlinspace"),
      "state[0].after_step: 'fold' is not one of none, clip, clip_below, clip_above, wrap");
  refused(replaced(kExpression, "name = \"x\"", "name = \"2x\""), "state name '2x' is not a name");
  refused(replaced(kExpression, "name = \"u\"", "name = \"x\""), "the name 'x' is used twice");
  refused(replaced(kExpression, "sample_time = 0.1", "sample_time = 0.1\nsubsteps = 0"),
          "model.substeps: 0 is below the least allowed, 1");
  // Found by fuzz_problem_file: a name muParser keeps for itself escaped as mu::ParserError (an
  // abort), and a huge linspace as std::bad_alloc.
  refused(replaced(kExpression, "name = \"x\"", "name = \"_pi\""),
          "the name '_pi' cannot be a variable");
  refused(replaced(kExpression, "linspace = 5", "linspace = 2222222222222221"),
          "centers are more than the 16777216 a dimension may have");
  refused(replaced(kExpression, "c = 0.5", "c = \"x + 1\""),
          "an expression of the states or actions is a variable, [model.variables]");
  refused(replaced(kExpression, "\"u - c*v\"", "\"v = 1\""),
          "expression derivatives[1] = \"v = 1\" assigns with '='");
  refused(replaced(kExpression, "\"u - c*v\"", "\"u, v\""),
          "expression derivatives[1] = \"u, v\" gives 2 values, not one");
  refused(replaced(kExpression, "c = 0.5", "c = \"1, 2\""), "is not one value");
  refused(
      replaced(kExpression, "[model.constants]",
               "[model.variables]\nf = \"g + 1\"\ng = \"x\"\n[model.constants]"),
      "model.variables.f: expression variable f = \"g + 1\" names 'g', a variable defined later");
  refused(replaced(kExpression, "[model.constants]", "[model.variables]\nf = 2\n[model.constants]"),
          "model.variables.f: expected a string");
  refused(
      replaced(kExpression, "[model.constants]", "[model.variables]\nc = \"x\"\n[model.constants]"),
      "the name 'c' is used twice");
  refused(
      replaced(kExpression, "reward = ", "goal = \"push > 0\"\nreward = ") +
          "\n[model.variables]\npush = \"u*x\"\n",
      "model.goal: expression goal = \"push > 0\" names 'push', a variable that uses an action");
  refused(replaced(kBuiltin, "gamma = 0.9", "gamma = 0.9\nserial_order = \"fortran\""),
          "solver.serial_order: unknown serial order 'fortran'");
  refused(replaced(kBuiltin, "gamma = 0.9", "gamma = 0.9\nvariant = \"parallel,jacobi\""),
          "solver.variant: 'parallel,jacobi': 'jacobi' is not one of parallel");
  refused(replaced(kBuiltin, "gamma = 0.9", "gamma = 0.9\nbound = -1"),
          "solver.bound: -1 is negative");
  // Line numbers point at the mistake: the key's own line, also for an expression.
  CHECK_THROWS_WITH(parse(replaced(kBuiltin, "gamma = 0.9", "gamma = \"x\"")),
                    Contains("line 20: solver.gamma"));
  CHECK_THROWS_WITH(parse(replaced(kExpression, "c = 0.5", "c = 0.5\nd = \"c +\"")),
                    Contains("line 11: model.constants.d: constant d"));
  CHECK_THROWS_WITH(
      parse(replaced(kExpression, "reward = \"-(x*x + v*v)\"", "reward = \"-(x*x + w)\"")),
      Contains("line 6: model.reward"));
}

TEST_CASE("variables are evaluated in order at every stage, and the goal sees the state's",
          "[problem-file][expression]") {
  // The same dynamics with and without variables: the same steps, bit for bit.
  const std::string with_variables = replaced(
      replaced(kExpression, "derivatives = [\"v\", \"u - c*v\"]",
               "derivatives = [\"v\", \"force - drag\"]\ngoal = \"near\""),
      "[model.constants]",
      "[model.variables]\ndrag = \"c*v\"\nforce = \"u + 0*drag\"\nnear = \"abs(x) < 0.3\"\n"
      "[model.constants]");
  const auto plain = parse(kExpression);
  const auto named = parse(with_variables);
  const auto& a = *plain.problem.model;
  const auto& b = *named.problem.model;
  std::vector<double> x(2), u(1), na(2), nb(2);
  for (double x0 : {-1.0, -0.25, 0.5}) {
    for (double v0 : {-0.5, 0.0, 0.75}) {
      for (double u0 : {-1.0, 1.0}) {
        x = {x0, v0};
        u = {u0};
        const auto ra = a.step(x, u, na);
        const auto rb = b.step(x, u, nb);
        CHECK(na == nb);
        CHECK(ra.reward == rb.reward);
      }
      CHECK(b.in_goal(std::vector<double>{x0, v0}) == (std::abs(x0) < 0.3));
    }
  }
  // The definition records the variables (a solution of another set is refused), and the
  // resolved file rebuilds them.
  CHECK_THAT(b.definition(), Contains("variables = [drag = c*v; force = u + 0*drag;"));
  CHECK(a.definition().find("variables") == std::string::npos);
  const auto again = fuzzyq::parse_problem_file(fuzzyq::to_problem_file(named), "resolved");
  CHECK(again.problem.model->definition() == b.definition());
}

TEST_CASE("the robot arm file steps as the toolbox's rarm equations",
          "[problem-file][expression]") {
  const auto def = fuzzyq::load_problem_file(kProblems / "robot-arm.toml");
  CHECK(def.problem.partition.size() == 13 * 7 * 13 * 7);
  CHECK(def.problem.actions.size() == 9);
  CHECK(def.options.serial_order == fuzzyq::SerialOrder::matlab);
  // rarm_transstandalone transcribed: M, C and the 2 x 2 solve by Cramer's rule, RK4 of Ts = 0.05
  // in 5 steps (ode4), angles wrapped into [-pi, pi), velocities clipped to +-2 pi.
  const double l1 = 0.4, l2 = 0.4, m1 = 1.25, m2 = 0.8, b1 = 0.08, b2 = 0.02;
  const double I1 = m1 * l1 * l1 / 3, I2 = m2 * l2 * l2 / 3, c1 = l1 / 2, c2 = l2 / 2;
  const double P1 = m1 * c1 * c1 + m2 * l1 * l1 + I1, P2 = m2 * c2 * c2 + I2, P3 = m2 * l1 * c2;
  const auto f = [&](const std::array<double, 4>& x, const std::array<double, 2>& tau) {
    const double s = std::sin(x[2]), c = std::cos(x[2]);
    const double M[2][2] = {{P1 + P2 + 2 * P3 * c, P2 + P3 * c}, {P2 + P3 * c, P2}};
    const double C[2][2] = {{b1 - P3 * x[3] * s, -P3 * (x[1] + x[3]) * s}, {P3 * x[1] * s, b2}};
    const double r[2] = {tau[0] - (C[0][0] * x[1] + C[0][1] * x[3]),
                         tau[1] - (C[1][0] * x[1] + C[1][1] * x[3])};
    const double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    return std::array<double, 4>{x[1], (M[1][1] * r[0] - M[0][1] * r[1]) / det, x[3],
                                 (M[0][0] * r[1] - M[1][0] * r[0]) / det};
  };
  const double pi = std::acos(-1.0);
  std::mt19937_64 rng(19);
  const auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  std::vector<double> next(4);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    std::array<double, 4> x{uniform(-pi, pi), uniform(-2 * pi, 2 * pi), uniform(-pi, pi),
                            uniform(-2 * pi, 2 * pi)};
    const std::array<double, 2> tau{1.5 * (trial % 3 - 1), 1.0 * (trial / 3 % 3 - 1)};
    const auto out = def.problem.model->step(std::vector<double>(x.begin(), x.end()),
                                             std::vector<double>(tau.begin(), tau.end()), next);
    CHECK(out.reward ==
          Approx(-(x[0] * x[0] + 0.05 * x[1] * x[1] + x[2] * x[2] + 0.05 * x[3] * x[3]))
              .epsilon(1e-14));
    std::array<double, 4> y = x;
    const double h = 0.05 / 5;
    for (int k = 0; k < 5; ++k) {
      const auto k1 = f(y, tau);
      std::array<double, 4> t{};
      for (int i = 0; i < 4; ++i) t[i] = y[i] + h / 2 * k1[i];
      const auto k2 = f(t, tau);
      for (int i = 0; i < 4; ++i) t[i] = y[i] + h / 2 * k2[i];
      const auto k3 = f(t, tau);
      for (int i = 0; i < 4; ++i) t[i] = y[i] + h * k3[i];
      const auto k4 = f(t, tau);
      for (int i = 0; i < 4; ++i) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    for (int i : {0, 2}) y[i] = std::fmod(std::fmod(y[i] + pi, 2 * pi) + 2 * pi, 2 * pi) - pi;
    for (int i : {1, 3}) y[i] = std::clamp(y[i], -2 * pi, 2 * pi);
    for (int i = 0; i < 4; ++i) worst = std::max(worst, std::abs(next[i] - y[i]));
  }
  CHECK(worst < 1e-12);
  // Its derivatives read like the equations: none longer than the mass-matrix solve.
  const auto* expr = dynamic_cast<const fuzzyq::ExpressionModel*>(def.problem.model.get());
  REQUIRE(expr != nullptr);
  for (const auto& e : expr->spec().dynamics) CHECK(e.size() <= 24);
}

TEST_CASE("a model that understates max_abs_reward is refused with the largest reward named",
          "[problem-file][validation]") {
  const auto def = parse(replaced(kExpression, "max_abs_reward = 10", "max_abs_reward = 1"));
  // |reward| = x^2 + v^2 reaches 2 at the corners of the 5 x 5 grid.
  CHECK_THROWS_WITH(fuzzyq::compile_model(def.problem),
                    Contains("declares max_abs_reward = 1, but |reward| reaches 2 at state 0 "
                             "(center [-1, -1]) with action 0 ([-1])") &&
                        Contains("declare at least 2"));
  CHECK_THROWS_AS(fuzzyq::compile_model(def.problem), fuzzyq::InputError);
  // An exact bound passes.
  const auto exact = parse(replaced(kExpression, "max_abs_reward = 10", "max_abs_reward = 2"));
  CHECK_NOTHROW(fuzzyq::compile_model(exact.problem));
}

TEST_CASE("[solver] sets the serial order, the bound and the variants, and writes them back",
          "[problem-file]") {
  const auto def = parse(replaced(kBuiltin, "gamma = 0.9",
                                  "gamma = 0.9\nserial_order = \"matlab\"\nbound = 0.5\n"
                                  "variant = \"serial-self,parallel\""));
  CHECK(def.options.serial_order == fuzzyq::SerialOrder::matlab);
  CHECK(def.options.bound == 0.5);
  CHECK(def.variants ==
        std::vector<fuzzyq::Variant>{fuzzyq::Variant::serial_self, fuzzyq::Variant::parallel});
  const auto again = fuzzyq::parse_problem_file(fuzzyq::to_problem_file(def), "resolved");
  CHECK(again.options.serial_order == def.options.serial_order);
  CHECK(again.options.bound == def.options.bound);
  CHECK(again.variants == def.variants);
  CHECK(parse(kBuiltin).variants.empty());
  CHECK(parse(kBuiltin).options.serial_order == fuzzyq::SerialOrder::c);
}

TEST_CASE("a problem file must be a regular file of at most 16 MiB", "[problem-file][validation]") {
  CHECK_THROWS_WITH(fuzzyq::load_problem_file("/dev/zero"),
                    Contains("problem file '/dev/zero' is not a regular file"));
  CHECK_THROWS_AS(fuzzyq::load_problem_file("/dev/zero"), fuzzyq::InputError);
  const fs::path big = fs::temp_directory_path() / "fuzzyq-big-problem.toml";
  {
    std::ofstream out(big);
    out << "# " << std::string((16u << 20) + 10, 'x') << "\n";
  }
  CHECK_THROWS_WITH(fuzzyq::load_problem_file(big),
                    Contains("more than the 16777216 a problem file may have"));
  fs::remove(big);
  CHECK_THROWS_AS(fuzzyq::load_problem_file("/no/such/problem.toml"), fuzzyq::IoError);
}

TEST_CASE("a file without [[state]] or [[action]] takes the built-in problem's", "[problem-file]") {
  const auto def = parse("[model]\nname = \"dc-motor\"\n");
  const auto builtin = fuzzyq::builtin_definition("dc-motor");
  CHECK(def.problem.partition.size() == builtin.problem.partition.size());
  CHECK(def.problem.actions.values() == builtin.problem.actions.values());
  CHECK(def.options.gamma == 0.95);
  // symlog and periodic grids as users write them.
  const auto grid = parse(R"toml(
[model]
name = "pendulum-swingup"
[[state]]
name = "angle"
periodic = true
linspace = 16
[[state]]
symlog = { n = 11, end_power = 2 }
)toml");
  const auto& angle = grid.problem.partition.dim(0);
  CHECK(angle.is_periodic());
  CHECK(angle.size() == 16);
  CHECK(angle.period() == 2 * 3.141592653589793);
  CHECK(angle.centers().front() == -3.141592653589793);
  CHECK(grid.problem.partition.dim(1).centers() ==
        fuzzyq::symmetric_log_grid(11, 15 * 3.141592653589793, 0, 2));
}
