// SPDX-License-Identifier: MIT
// fuzzyq.ode45: the library's transcription of GNU Octave's ode45 (fuzzyq/ode45.hpp) for a model
// written in numpy, so that a toolbox model integrated by ode45 under Octave can be reproduced to
// the bit from Python as from a problem file. The right-hand side is called once per stage for
// all the rows at that stage, with their slices of the per-row arguments.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <vector>

#include "bindings.hpp"
#include "fuzzyq/ode45.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace fuzzyq::python {

namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::array integrate(const py::function& f, const py::object& x0, double t, const py::tuple& args,
                    double rel_tol, double abs_tol, std::optional<double> max_step,
                    std::optional<double> initial_step, bool norm_control, std::size_t outputs) {
  const Doubles given = Doubles::ensure(x0);
  if (!given || given.ndim() < 1 || given.ndim() > 2 || given.size() == 0) {
    throw py::type_error(
        fmt::format("ode45: X = {} is not an array of states (n, dims) or one state (dims,)",
                    py::repr(x0).cast<std::string>()));
  }
  const bool one = given.ndim() == 1;
  const auto n = static_cast<std::size_t>(one ? 1 : given.shape(0));
  const auto d = static_cast<std::size_t>(one ? given.shape(0) : given.shape(1));
  std::vector<py::object> per_row;
  for (std::size_t a = 0; a < args.size(); ++a) {
    const py::array arg = py::array::ensure(args[a]);
    if (!arg || arg.ndim() < 1 || static_cast<std::size_t>(arg.shape(0)) != n) {
      throw std::invalid_argument(fmt::format(
          "ode45: args[{}] must be an array of {} rows, one per state (it is sliced with them)", a,
          n));
    }
    per_row.push_back(arg);
  }
  Ode45Options o;
  o.rel_tol = rel_tol;
  o.abs_tol = abs_tol;
  o.max_step = max_step;
  o.initial_step = initial_step;
  o.norm_control = norm_control;
  o.outputs = outputs;
  std::vector<double> x(given.data(), given.data() + given.size());
  const BatchRhs rhs = [&](std::span<const double> y, std::span<double> dy,
                           std::span<const std::size_t> rows) {
    const std::size_t m = rows.size();
    py::array_t<double> Y({m, d});
    std::memcpy(Y.mutable_data(), y.data(), y.size_bytes());
    py::list call;
    call.append(Y);
    if (!per_row.empty()) {
      py::array_t<std::int64_t> index(static_cast<py::ssize_t>(m));
      for (std::size_t q = 0; q < m; ++q)
        index.mutable_data()[q] = static_cast<std::int64_t>(rows[q]);
      for (const py::object& a : per_row) call.append(m == n ? a : a[index]);
    }
    const py::object out = f(*py::tuple(call));
    const Doubles values = Doubles::ensure(out);
    const bool fits =
        values &&
        ((values.ndim() == 2 && static_cast<std::size_t>(values.shape(0)) == m &&
          static_cast<std::size_t>(values.shape(1)) == d) ||
         (m == 1 && values.ndim() == 1 && static_cast<std::size_t>(values.shape(0)) == d));
    if (!fits) {
      throw py::type_error(fmt::format(
          "ode45: f returned {} for {} states of {} components; expected an array of shape ({}, "
          "{})",
          py::repr(py::hasattr(out, "shape") ? py::object(out.attr("shape")) : out)
              .cast<std::string>(),
          m, d, m, d));
    }
    std::memcpy(dy.data(), values.data(), dy.size_bytes());
  };
  ode45(rhs, x, d, t, o);
  py::array_t<double> result =
      one ? py::array_t<double>(static_cast<py::ssize_t>(d)) : py::array_t<double>({n, d});
  std::memcpy(result.mutable_data(), x.data(), x.size() * sizeof(double));
  return result;
}

}  // namespace

void bind_integrators(py::module_& m) {
  m.def(
      "ode45", &integrate, "f"_a, "X"_a, "t"_a, py::kw_only(), "args"_a = py::tuple(),
      "rel_tol"_a = 1e-3, "abs_tol"_a = 1e-6, "max_step"_a = py::none(),
      "initial_step"_a = py::none(), "norm_control"_a = false, "outputs"_a = 1,
      "GNU Octave's ode45, bit for bit: the states X ((n, dims), or one state (dims,)) integrated "
      "over [0, t] by x' = f(x), each row with its own steps exactly as Octave's ode45 from that "
      "row, returned as the states at t. f(Y, *args) -> dY is called once per stage with the "
      "rows at that stage (Y of shape (m, dims)) and their rows of each array in `args` (e.g. "
      "the actions U, sliced with the states). rel_tol, abs_tol, max_step (default t / 10), "
      "initial_step (default Octave's starting step) and norm_control are odeset's RelTol, "
      "AbsTol, MaxStep, InitialStep and NormControl; outputs = k > 1 reads the state at t from "
      "the interpolant, as ode45(f, linspace(0, t, k + 1), x0) does. A problem file's "
      "integrator = \"ode45\" is the same code.");
}

}  // namespace fuzzyq::python
