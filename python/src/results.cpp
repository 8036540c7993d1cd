// SPDX-License-Identifier: MIT
// fuzzyq.Result: a solve's numbers, its theta as a read-only array over the result's own storage
// (no copy), and its policies and Q-function over batches of states.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <fmt/format.h>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "bindings.hpp"
#include "fuzzyq/evaluation.hpp"
#include "fuzzyq/memory.hpp"
#include "fuzzyq/simulation.hpp"
#include "interruption.hpp"
#include "states_array.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace fuzzyq::python {

namespace {

// f(i, x_i, out_i) for every row of X, in parallel without the GIL; out has `width` per row.
template <class F>
py::array_t<double> per_state(const py::object& x, std::size_t dims, std::size_t width,
                              const F& f) {
  auto [rows, one] = states_of(x, dims);
  const auto n = static_cast<std::size_t>(rows.shape(0));
  py::array_t<double> out({n, width});
  const double* in = rows.data();
  double* into = out.mutable_data();
  // Without the GIL, and stopped by Ctrl-C between blocks of 256 states (the array is then
  // dropped and KeyboardInterrupt raised).
  interruptibly([&](const auto& stop) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        if (stop()) return;
                        for (std::size_t i = range.begin(); i != range.end(); ++i) {
                          f(std::span<const double>(in + i * dims, dims),
                            std::span<double>(into + i * width, width));
                        }
                      });
    return 0;
  });
  if (one) return out.reshape({static_cast<py::ssize_t>(width)});
  return out;
}

// The result's crisp or interpolated policy, made on first use (with the GIL held).
const Policy& policy_of(ResultHandle& h, bool interpolated) {
  const Problem& p = h.problem->problem;
  if (interpolated) {
    if (!h.interpolated) h.interpolated = std::make_unique<InterpolatedPolicy>(p, h.result.theta);
    return *h.interpolated;
  }
  if (!h.greedy) h.greedy = std::make_unique<GreedyPolicy>(p, h.result.theta);
  return *h.greedy;
}

// States as the model's own: finite (states_of) and inside its bounds, where the model would
// otherwise clip a start without a word.
std::vector<std::vector<double>> starts_of(const py::object& x, const Model& model,
                                           const char* name) {
  const Box box = model.state_bounds();
  const StatesArray rows = states_of(x, box.lower.size(), name).first;
  std::vector<std::vector<double>> out;
  for (py::ssize_t i = 0; i < rows.shape(0); ++i) {
    std::vector<double> x0(rows.data(i), rows.data(i) + rows.shape(1));
    for (std::size_t k = 0; k < x0.size(); ++k) {
      if (x0[k] < box.lower[k] || x0[k] > box.upper[k]) {
        throw std::invalid_argument(
            fmt::format("start {} component {} is {}, outside the model's bounds [{}, {}]", i, k,
                        x0[k], box.lower[k], box.upper[k]));
      }
    }
    out.push_back(std::move(x0));
  }
  return out;
}

py::dict plan_dict(const SweepPlan& p) {
  py::list measured;
  for (const auto& t : p.measured)
    measured.append(py::dict("body"_a = t.body, "seconds"_a = t.seconds));
  return py::dict("body"_a = p.body, "layout"_a = p.layout, "decided_by"_a = p.decided_by,
                  "why"_a = p.why, "cpu_target"_a = p.cpu_target, "measured"_a = measured);
}

}  // namespace

py::object warm_start_dict(const std::optional<WarmStartRecord>& record) {
  if (!record) return py::none();
  const WarmStartRecord& w = *record;
  if (!w.solution.empty()) {
    return py::dict("solution"_a = w.solution.string(), "variant"_a = w.variant,
                    "seconds"_a = w.seconds);
  }
  return py::dict("grid"_a = w.grid, "variant"_a = w.variant, "certificate"_a = w.certificate,
                  "rows"_a = w.rows, "iterations"_a = w.iterations,
                  "solve_seconds"_a = w.solve_seconds, "seconds"_a = w.seconds);
}

void bind_results(py::module_& m) {
  py::class_<ResultHandle, std::shared_ptr<ResultHandle>>(
      m, "Result", "One variant's solve: its iterations, deltas, stop reason, bound and theta.")
      .def_property_readonly(
          "variant", [](const ResultHandle& h) { return std::string(to_string(h.result.variant)); })
      .def_property_readonly("problem", [](const ResultHandle& h) { return h.problem; })
      .def_property_readonly("iterations",
                             [](const ResultHandle& h) { return h.result.iterations; })
      .def_property_readonly(
          "deltas",
          [](const ResultHandle& h) {
            return py::array_t<double>(static_cast<py::ssize_t>(h.result.deltas.size()),
                                       h.result.deltas.data());
          },
          "||theta_k - theta_k-1||_inf of every sweep")
      .def_property_readonly(
          "stop_reason",
          [](const ResultHandle& h) { return std::string(to_string(h.result.stop_reason)); })
      .def_property_readonly("converged",
                             [](const ResultHandle& h) { return h.result.converged(); })
      .def_property_readonly("final_delta",
                             [](const ResultHandle& h) { return h.result.final_delta(); })
      .def_property_readonly(
          "error_bound", [](const ResultHandle& h) { return h.result.error_bound(); },
          "the a-posteriori bound on ||theta - theta*||_inf: gamma delta / (1 - gamma), or the "
          "span "
          "bound once a certificate='span' solve converged")
      .def_property_readonly(
          "seconds", [](const ResultHandle& h) { return h.result.seconds; },
          "wall time of the sweeps")
      .def_property_readonly("threads", [](const ResultHandle& h) { return h.result.threads; })
      .def_property_readonly("blocks", [](const ResultHandle& h) { return h.result.blocks; })
      .def_property_readonly(
          "_theta_address",
          [](const ResultHandle& h) {
            return reinterpret_cast<std::uintptr_t>(h.result.theta.data());
          },
          "the address of the library's theta storage (for the test that theta is not copied)")
      .def_property_readonly(
          "compile_seconds", [](const ResultHandle& h) { return h.compile_seconds; },
          "the seconds of compiling the table it was solved on (0 for a loaded solution)")
      .def_property_readonly(
          "warm_start", [](const ResultHandle& h) { return warm_start_dict(h.warm_start); },
          "where the solve started when not from zero or theta0 (results.json's warm_start "
          "record): warm_grid's coarse solve (its grid, variant, certificate, rows, iterations, "
          "solve_seconds, and seconds, its compile, sweeps and interpolation), or warm_start's "
          "saved solution (its solution directory, variant and seconds); None otherwise")
      .def_property_readonly(
          "solve_plan",
          [](const ResultHandle& h) -> py::object {
            if (h.solve_plan.empty()) return py::none();
            return py::module_::import("json").attr("loads")(h.solve_plan);
          },
          "the route the solve took and why (results.json's solve_plan: decided_by, route, "
          "variants, certificate, serial_order, warm_grid, warm_variant, choices), or None for a "
          "loaded solution")
      .def_property_readonly(
          "plan", [](const ResultHandle& h) { return plan_dict(h.result.plan); },
          "how the sweeps ran, and why (results.json's plan)")
      .def_property_readonly(
          "options",
          [](const ResultHandle& h) {
            const SolverOptions& o = h.result.options;
            return py::dict("gamma"_a = o.gamma, "delta"_a = o.delta, "max_iter"_a = o.max_iter,
                            "bound"_a = o.bound, "threads"_a = o.threads,
                            "serial_order"_a = std::string(to_string(o.serial_order)),
                            "sweep_order"_a = std::string(to_string(o.sweep_order)),
                            "certificate"_a = std::string(to_string(o.certificate)));
          })
      .def_property_readonly(
          "theta",
          [](py::object self) {
            const ResultHandle& h = self.cast<const ResultHandle&>();
            const auto m = static_cast<py::ssize_t>(h.result.actions);
            py::array_t<double> a({static_cast<py::ssize_t>(h.result.states), m},
                                  {m * static_cast<py::ssize_t>(sizeof(double)),
                                   static_cast<py::ssize_t>(sizeof(double))},
                                  h.result.theta.data(), self);
            a.attr("setflags")("write"_a = false);
            return a;
          },
          "theta (states x actions): a read-only view of the result's own storage, no copy")
      .def(
          "policy",
          [](ResultHandle& h, const py::object& x, bool interpolated) {
            const Problem& p = h.problem->problem;
            const Policy& policy = policy_of(h, interpolated);
            return per_state(
                x, p.partition.dims(), p.actions.dims(),
                [&](std::span<const double> s, std::span<double> u) { policy.act(s, u); });
          },
          "X"_a, "interpolated"_a = false,
          "The actions for states X ((n, dims) or (dims,)): the crisp greedy policy, or the "
          "paper's interpolated one.")
      .def(
          "q",
          [](const ResultHandle& h, const py::object& x) {
            const Problem& p = h.problem->problem;
            const std::size_t m = p.actions.size();
            const std::vector<double>& theta = h.result.theta;
            return per_state(
                x, p.partition.dims(), m, [&](std::span<const double> s, std::span<double> q) {
                  std::vector<std::int32_t> index(p.partition.max_nonzeros());
                  std::vector<double> degree(index.size());
                  const std::size_t n = p.partition.membership(s, index, degree);
                  for (std::size_t j = 0; j < m; ++j) {
                    double sum = 0.0;
                    for (std::size_t k = 0; k < n; ++k) {
                      sum += degree[k] * theta[static_cast<std::size_t>(index[k]) * m + j];
                    }
                    q[j] = sum;
                  }
                });
          },
          "X"_a,
          "The interpolated Q-values sum_i mu_i(x) theta_ij of states X: (n, actions), or "
          "(actions,) for one state.")
      .def(
          "simulate",
          [](ResultHandle& h, const py::object& x0, std::size_t steps, bool interpolated,
             std::uint64_t seed) {
            const Model& model = *h.problem->problem.model;
            const std::vector<std::vector<double>> start = starts_of(x0, model, "x0");
            if (start.size() != 1) throw std::invalid_argument("x0 must be one state");
            const Policy& policy = policy_of(h, interpolated);
            // The trajectory and the arrays it is copied into, refused as a MemoryError before
            // either is allocated (the library checks its own half again).
            if (steps <= kMaxSimulationSteps) {
              const std::size_t d = model.state_dim(), du = model.action_dim();
              check_memory(2 * (steps + 1) * (d + du + 1) * sizeof(double),
                           fmt::format("a trajectory of {} steps and its arrays", steps),
                           std::nullopt, "");
            }
            const Trajectory t = interruptibly([&](const auto& stop) {
              return simulate(model, policy, start[0], steps, h.result.options.gamma, stop, seed);
            });
            const auto n = static_cast<py::ssize_t>(t.steps());
            const auto matrix = [](const std::vector<double>& v, py::ssize_t rows,
                                   std::size_t cols) {
              return py::array_t<double>({rows, static_cast<py::ssize_t>(cols)}, v.data());
            };
            return py::dict("states"_a = matrix(t.states, n + 1, t.state_dim),
                            "actions"_a = matrix(t.actions, n, t.action_dim),
                            "rewards"_a = py::array_t<double>(n, t.rewards.data()),
                            "discounted_return"_a = t.discounted_return,
                            "terminated"_a = t.terminated, "sample_time"_a = t.sample_time);
          },
          "x0"_a, "steps"_a, "interpolated"_a = false, "seed"_a = 0,
          "Runs the policy on the model's true dynamics from x0 for at most `steps` steps (fewer "
          "when a terminal state is reached): a dict of states ((steps + 1) x dims), actions, "
          "rewards, the discounted return (the solve's gamma), terminated and sample_time. A "
          "model with disturbances draws them at every step from their distributions with "
          "`seed`: the same seed, the same run.")
      .def(
          "evaluate",
          [](ResultHandle& h, const py::object& starts, bool interpolated, double epsilon,
             int threads, std::size_t runs, std::uint64_t seed) {
            const Model& model = *h.problem->problem.model;
            const std::vector<std::vector<double>> x0 = starts_of(starts, model, "starts");
            const Policy& policy = policy_of(h, interpolated);
            EvaluationOptions o;
            o.gamma = h.result.options.gamma;
            o.epsilon = epsilon;
            o.threads = threads;
            o.runs = runs;
            o.seed = seed;
            const PolicyEvaluation e = interruptibly(
                [&](const auto& stop) { return evaluate_policy(model, policy, x0, o, stop); });
            const auto n = static_cast<py::ssize_t>(e.starts.size());
            py::array_t<double> returns(n), errors(n);
            py::array_t<bool> reached(n);
            for (py::ssize_t i = 0; i < n; ++i) {
              const StartOutcome& o = e.starts[static_cast<std::size_t>(i)];
              returns.mutable_at(i) = o.discounted_return;
              errors.mutable_at(i) = o.return_standard_error;
              reached.mutable_at(i) = o.reached_goal;
            }
            return py::dict(
                "horizon"_a = e.horizon, "runs"_a = e.runs, "mean_return"_a = e.mean_return,
                "mean_return_standard_error"_a = e.mean_return_standard_error,
                "min_return"_a = e.min_return, "max_return"_a = e.max_return, "returns"_a = returns,
                "return_standard_errors"_a = errors, "reached_goal"_a = reached,
                "fraction_reaching_goal"_a =
                    e.has_goal ? py::object(py::float_(e.fraction_reaching_goal)) : py::none(),
                "fraction_terminated"_a = e.fraction_terminated);
          },
          "starts"_a, "interpolated"_a = false, "epsilon"_a = 0.01, "threads"_a = 0, "runs"_a = 1,
          "seed"_a = 0,
          "The policy's discounted returns from each start ((n, dims)), each to precision "
          "`epsilon` (which sets the horizon), as `fuzzyq evaluate` computes them: a dict of the "
          "horizon, the mean, min and max return, the returns and whether each start reached the "
          "model's goal (fraction_reaching_goal is None for a model without one). A model with "
          "disturbances runs `runs` times from each start, drawing them with seeds from `seed`: "
          "each return is then the mean over the runs, with its standard error (0 for one "
          "run).")
      // Pickled and deep-copied (joblib, multiprocessing, caches) through the solution format.
      .def(py::pickle(&result_state, &result_from_state))
      .def("__repr__", [](const ResultHandle& h) {
        return fmt::format("<fuzzyq.Result {}: {} iterations, {}, bound {:.4g}>",
                           to_string(h.result.variant), h.result.iterations,
                           to_string(h.result.stop_reason), h.result.error_bound());
      });
}

}  // namespace fuzzyq::python
