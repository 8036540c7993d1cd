// SPDX-License-Identifier: MIT
// fuzzyq.problem(name, grid=..., **parameters), fuzzyq.problem_file(path), fuzzyq.problems(), and
// what a Problem shows: its centres, periods, actions and the solver settings it asks for.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "bindings.hpp"
#include "fuzzyq/model.hpp"
#include "fuzzyq/partition.hpp"
#include "fuzzyq/problem.hpp"
#include "fuzzyq/problems/registry.hpp"
#include "states_array.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace fuzzyq::python {

namespace {

py::dict options_dict(const SolverOptions& o) {
  return py::dict("gamma"_a = o.gamma, "delta"_a = o.delta, "max_iter"_a = o.max_iter,
                  "bound"_a = o.bound, "serial_order"_a = std::string(to_string(o.serial_order)));
}

}  // namespace

void bind_problems(py::module_& m) {
  py::class_<ProblemDefinition, std::shared_ptr<ProblemDefinition>>(
      m, "Problem",
      "A control problem: its model, the fuzzy partition of its states (triangular membership "
      "functions over the centres of each dimension), its discrete actions and the solver "
      "settings it asks for. Made by fuzzyq.problem() or fuzzyq.problem_file().")
      .def_property_readonly("name", [](const ProblemDefinition& d) { return d.problem.name; })
      .def_property_readonly("description",
                             [](const ProblemDefinition& d) { return d.description; })
      .def_property_readonly("dims",
                             [](const ProblemDefinition& d) { return d.problem.partition.dims(); })
      .def_property_readonly(
          "states", [](const ProblemDefinition& d) { return d.problem.partition.size(); },
          "the number of centres (the product of the centres per dimension)")
      .def_property_readonly(
          "centers",
          [](const ProblemDefinition& d) {
            py::list out;
            for (std::size_t k = 0; k < d.problem.partition.dims(); ++k) {
              const auto& c = d.problem.partition.dim(k).centers();
              out.append(py::array_t<double>(static_cast<py::ssize_t>(c.size()), c.data()));
            }
            return out;
          },
          "the centres of each state dimension, a list of arrays")
      .def_property_readonly(
          "periods",
          [](const ProblemDefinition& d) {
            std::vector<std::optional<double>> out;
            for (std::size_t k = 0; k < d.problem.partition.dims(); ++k) {
              const auto& dim = d.problem.partition.dim(k);
              out.push_back(dim.is_periodic() ? std::optional<double>(dim.period()) : std::nullopt);
            }
            return out;
          },
          "each dimension's period, or None for a clamped one")
      .def_property_readonly(
          "actions",
          [](const ProblemDefinition& d) {
            const ActionGrid& a = d.problem.actions;
            py::array_t<double> out({a.size(), a.dims()});
            auto w = out.mutable_unchecked<2>();
            for (std::size_t j = 0; j < a.size(); ++j) {
              const std::vector<double> u = a.action(j);
              for (std::size_t k = 0; k < u.size(); ++k)
                w(static_cast<py::ssize_t>(j), static_cast<py::ssize_t>(k)) = u[k];
            }
            return out;
          },
          "the discrete actions, one row each (actions x action dimensions)")
      .def_property_readonly(
          "options", [](const ProblemDefinition& d) { return options_dict(d.options); },
          "the solver settings the problem asks for (its file's, or the built-in's)")
      .def_property_readonly("variants",
                             [](const ProblemDefinition& d) {
                               std::vector<std::string> out;
                               for (Variant v : d.variants) out.emplace_back(to_string(v));
                               return out;
                             })
      .def(
          "with_grid",
          [](const ProblemDefinition& d, const std::vector<std::size_t>& counts) {
            ProblemDefinition out = d;
            out.problem = with_uniform_grid(d.problem, counts);
            return out;
          },
          "counts"_a,
          "The same problem on counts[k] evenly spaced centres in each dimension k (a clamped "
          "dimension over its outer centres, a periodic one around its circle).")
      .def_property_readonly(
          "state_bounds",
          [](const ProblemDefinition& d) {
            const Box b = d.problem.model->state_bounds();
            return py::make_tuple(
                py::array_t<double>(static_cast<py::ssize_t>(b.lower.size()), b.lower.data()),
                py::array_t<double>(static_cast<py::ssize_t>(b.upper.size()), b.upper.data()));
          },
          "the model's state bounds: (lower, upper)")
      .def_property_readonly(
          "sample_time", [](const ProblemDefinition& d) { return d.problem.model->sample_time(); })
      .def_property_readonly(
          "state_names", [](const ProblemDefinition& d) { return d.problem.model->state_names(); })
      .def_property_readonly(
          "action_names",
          [](const ProblemDefinition& d) { return d.problem.model->action_names(); })
      .def(
          "step",
          [](const ProblemDefinition& d, const py::object& x, const py::object& u) {
            const Model& model = *d.problem.model;
            const auto [xs, one] = states_of(x, model.state_dim());
            const auto us = states_of(u, model.action_dim(), "U").first;
            if (us.shape(0) != xs.shape(0)) {
              throw std::invalid_argument(
                  fmt::format("{} states and {} actions: one each", xs.shape(0), us.shape(0)));
            }
            const auto n = static_cast<std::size_t>(xs.shape(0));
            const std::size_t dx = model.state_dim(), du = model.action_dim();
            py::array_t<double> next({n, dx});
            py::array_t<double> reward(static_cast<py::ssize_t>(n));
            py::array_t<bool> terminal(static_cast<py::ssize_t>(n));
            double* into = next.mutable_data();
            double* r = reward.mutable_data();
            bool* t = terminal.mutable_data();
            {
              py::gil_scoped_release unlocked;
              tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64),
                                [&](const tbb::blocked_range<std::size_t>& range) {
                                  for (std::size_t i = range.begin(); i != range.end(); ++i) {
                                    const StepOutcome o =
                                        model.step(std::span<const double>(xs.data() + i * dx, dx),
                                                   std::span<const double>(us.data() + i * du, du),
                                                   std::span<double>(into + i * dx, dx));
                                    r[i] = o.reward;
                                    t[i] = o.terminal;
                                  }
                                });
            }
            if (one) {
              return py::make_tuple(next.reshape({static_cast<py::ssize_t>(dx)}), py::float_(r[0]),
                                    py::bool_(t[0]));
            }
            return py::make_tuple(next, reward, terminal);
          },
          "X"_a, "U"_a,
          "One step of the model's true dynamics for states X and actions U ((n, dims) and (n, "
          "action dims), or one of each): (X_next, rewards, terminal), in parallel without the "
          "GIL.")
      .def(
          "in_goal",
          [](const ProblemDefinition& d, const py::object& x) {
            const Model& model = *d.problem.model;
            if (!model.has_goal()) return py::object(py::none());
            const auto xs = states_of(x, model.state_dim()).first;
            py::array_t<bool> out(xs.shape(0));
            for (py::ssize_t i = 0; i < xs.shape(0); ++i) {
              out.mutable_at(i) = model.in_goal(
                  std::span<const double>(xs.data(i), static_cast<std::size_t>(xs.shape(1))));
            }
            return py::object(out);
          },
          "X"_a, "Whether each state is in the model's goal set; None for a model without one.")
      .def(
          "memberships",
          [](const ProblemDefinition& d, const py::object& x) {
            const ProductPartition& part = d.problem.partition;
            const StatesArray rows = states_of(x, part.dims()).first;
            const auto n = static_cast<std::size_t>(rows.shape(0));
            std::vector<std::int64_t> indptr(n + 1, 0);
            std::vector<std::int32_t> indices;
            std::vector<double> data;
            {
              py::gil_scoped_release unlocked;
              std::vector<std::int32_t> index(part.max_nonzeros());
              std::vector<double> degree(index.size());
              for (std::size_t i = 0; i < n; ++i) {
                const std::size_t k = part.membership(
                    std::span<const double>(rows.data() + i * part.dims(), part.dims()), index,
                    degree);
                const auto used = static_cast<std::ptrdiff_t>(k);
                indices.insert(indices.end(), index.begin(), index.begin() + used);
                data.insert(data.end(), degree.begin(), degree.begin() + used);
                indptr[i + 1] = static_cast<std::int64_t>(indices.size());
              }
            }
            const auto as_array = [](const auto& v) {
              return py::array_t<typename std::decay_t<decltype(v)>::value_type>(
                  static_cast<py::ssize_t>(v.size()), v.data());
            };
            return py::make_tuple(as_array(indptr), as_array(indices), as_array(data));
          },
          "X"_a,
          "The nonzero membership degrees mu_i(x) of states X ((n, dims)) as CSR arrays (indptr, "
          "indices, data); fuzzyq.degrees makes them a SciPy sparse matrix.")
      .def(
          "to_problem_file", [](const ProblemDefinition& d) { return to_problem_file(d); },
          "The problem as a problem file's text (TOML) that rebuilds it exactly.")
      // Pickled (joblib, multiprocessing, caches, copy.deepcopy) by fuzzyq's Problem.__reduce__:
      // a built-in or file problem as this text, which rebuilds it exactly; a model written in
      // Python as the call of model_problem that made it, its functions by reference.
      .def_property_readonly(
          "_rebuild", [](const ProblemDefinition& d) { return model_rebuild(d); },
          "(args, kwargs) of the fuzzyq.model_problem call that made it, or None")
      .def("__repr__", [](const ProblemDefinition& d) {
        return "<fuzzyq.Problem '" + d.problem.name +
               "': " + std::to_string(d.problem.partition.size()) + " states, " +
               std::to_string(d.problem.actions.size()) + " actions>";
      });

  m.def(
      "problem",
      [](const std::string& name, const std::optional<std::vector<std::size_t>>& grid,
         const py::kwargs& parameters) {
        ProblemDefinition d = builtin_definition(name);
        if (!parameters.empty()) {
          ParameterValues values;
          for (const auto& [key, value] : parameters)
            values[py::cast<std::string>(key)] = py::cast<double>(value);
          d.problem = make_problem(name, values);
        }
        if (grid) d.problem = with_uniform_grid(d.problem, *grid);
        return d;
      },
      "name"_a, "grid"_a = py::none(),
      "A built-in problem by name (fuzzyq.problems() lists them), optionally on a uniform grid of "
      "grid[k] centres per dimension and with its model's parameters given by keyword.");
  m.def(
      "problem_file", [](const std::filesystem::path& path) { return load_problem_file(path); },
      "path"_a, "A problem file (TOML, docs/PROBLEM_FILES.md).");
  m.def("problems", &problem_names, "The names of the built-in problems.");
  m.def(
      "_problem_from_text",
      [](const std::string& text) { return parse_problem_file(text, "a pickled problem"); },
      "text"_a, "A problem from its resolved problem file's text (unpickling).");
  m.def(
      "linspace",
      [](double a, double b, std::size_t n) {
        const std::vector<double> v = linspace(a, b, n);
        return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
      },
      "a"_a, "b"_a, "n"_a,
      "n values from a to b as MATLAB's linspace computes them (symmetric from both ends, the "
      "middle one exactly 0 when a = -b): the centres the built-in problems use. numpy's "
      "linspace differs from it in the last bits.");
}

}  // namespace fuzzyq::python
