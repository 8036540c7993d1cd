// SPDX-License-Identifier: MIT
// Your own system in C++ with libfuzzyq: a cart on a frictionless track (a double integrator,
// x'' = u / m), to be brought to rest at the origin. The model is a small class; the library
// compiles it, solves it with both of the paper's algorithms, saves and reloads the solution,
// evaluates the policy from a grid of starts and draws the figures of the solution. Exit status 0
// only if every step checks out.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fuzzyq/fuzzyq.hpp>
#include <memory>

namespace {

class Cart final : public fuzzyq::Model {
 public:
  explicit Cart(double mass) : mass_(mass), discrete_(discretize(mass)) {}

  std::string name() const override { return "example-cart"; }
  std::size_t state_dim() const override { return 2; }
  std::size_t action_dim() const override { return 1; }
  fuzzyq::Box state_bounds() const override { return {{-1.0, -1.0}, {1.0, 1.0}}; }
  double sample_time() const override { return 0.1; }
  std::vector<std::string> state_names() const override { return {"position", "velocity"}; }
  std::vector<std::string> action_names() const override { return {"force"}; }
  // What identifies the model in a saved solution: change the mass and the solution is refused.
  std::vector<std::pair<std::string, double>> parameters() const override {
    return {{"mass", mass_}};
  }
  double max_abs_reward() const override { return 2.0 + 0.1; }

  fuzzyq::StepOutcome step(std::span<const double> x, std::span<const double> u,
                           std::span<double> next) const override {
    discrete_.step(x, u, next);  // exact zero-order hold of x'' = u / m
    next[0] = std::clamp(next[0], -1.0, 1.0);
    next[1] = std::clamp(next[1], -1.0, 1.0);
    return {-(x[0] * x[0] + x[1] * x[1]) - 0.1 * u[0] * u[0], false};
  }
  // Evaluation reports when the cart first comes to rest near the origin.
  bool has_goal() const override { return true; }
  bool in_goal(std::span<const double> x) const override {
    return std::fabs(x[0]) <= 0.1 && std::fabs(x[1]) <= 0.1;
  }

 private:
  static fuzzyq::DiscreteLinearSystem discretize(double mass) {
    const double a[] = {0.0, 1.0, 0.0, 0.0};
    const double b[] = {0.0, 1.0 / mass};
    return fuzzyq::zero_order_hold(a, b, 2, 1, 0.1);
  }
  double mass_;
  fuzzyq::DiscreteLinearSystem discrete_;
};

fuzzyq::Problem cart_problem(double mass) {
  return {"cart", std::make_shared<Cart>(mass),
          fuzzyq::ProductPartition({fuzzyq::TriangularPartition::uniform(-1.0, 1.0, 21),
                                    fuzzyq::TriangularPartition::uniform(-1.0, 1.0, 21)}),
          fuzzyq::ActionGrid({{-1.0, -0.5, 0.0, 0.5, 1.0}})};
}

bool check(bool ok, const char* what) {
  std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "cart-solution";
  const fuzzyq::Problem problem = cart_problem(1.0);
  const fuzzyq::CompiledModel table = fuzzyq::compile_model(problem);
  fuzzyq::SolverOptions options;
  options.gamma = 0.95;
  options.delta = 1e-4;
  const auto parallel = fuzzyq::solve(table, fuzzyq::Variant::parallel, options);
  const auto serial = fuzzyq::solve(table, fuzzyq::Variant::serial, options);
  std::printf("libfuzzyq %s: parallel %d iterations, serial %d, bound %.3g\n", fuzzyq::version(),
              parallel.iterations, serial.iterations, serial.error_bound());

  fuzzyq::save_solution(dir, problem, {parallel, serial});
  const fuzzyq::Solution loaded = fuzzyq::load_solution(dir, problem);  // serial by default
  bool ok = check(parallel.converged() && serial.converged(), "both variants converged");
  ok &= check(serial.iterations <= parallel.iterations, "serial needs no more sweeps (Prop. 3)");
  ok &= check(loaded.result().theta == serial.theta, "the reloaded theta is bitwise the saved one");
  ok &= check(loaded.result().options.gamma == 0.95, "the reloaded solution knows its gamma");
  bool refused = false;
  try {
    (void)fuzzyq::load_solution(dir, cart_problem(2.0));
  } catch (const std::invalid_argument& e) {
    refused = std::string(e.what()).find("'mass'") != std::string::npos;
  }
  ok &= check(refused, "a heavier cart's problem refuses this solution");

  const fuzzyq::InterpolatedPolicy policy(problem, loaded.result().theta);
  const auto starts = fuzzyq::grid_of_starts(problem.model->state_bounds(), {5, 5});
  fuzzyq::EvaluationOptions eo;
  eo.gamma = loaded.result().options.gamma;
  const auto ev = fuzzyq::evaluate_policy(*problem.model, policy, starts, eo);
  std::printf("evaluation: %zu starts, mean return %.4f, %.0f%% come to rest at the origin\n",
              ev.starts.size(), ev.mean_return, 100.0 * ev.fraction_reaching_goal);
  ok &= check(ev.fraction_reaching_goal == 1.0,
              "the policy brings the cart to rest from every start");

  // The figures: the library computes their data from the model and theta; plot.py draws them.
  fuzzyq::FigureOptions figures;
  figures.gamma = eo.gamma;
  figures.variant = "serial";
  figures.starts = {{-1.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}};
  fuzzyq::DrawOptions draw;
#ifdef FUZZYQ_PLOT_SCRIPT
  draw.script = FUZZYQ_PLOT_SCRIPT;  // this installation's, wherever it was moved
#endif
  draw.formats = "png";
  fuzzyq::draw_figures(dir / "figures",
                       fuzzyq::figure_data(problem, loaded.result().theta, loaded.results, figures),
                       draw);
  ok &= check(std::filesystem::exists(dir / "figures" / "policy.png") &&
                  std::filesystem::exists(dir / "figures" / "convergence.png"),
              "the figures of the solution are drawn");
  return ok ? 0 : 1;
}
