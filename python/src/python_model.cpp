// SPDX-License-Identifier: MIT
// A model written in Python: a vectorised step(X, U) -> (X_next, R[, terminal]) over numpy arrays,
// which the compiler calls once per block of samples (Model::step_batch), and the problem built on
// it (fuzzyq.model_problem in the package wraps _model_problem below).
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "callback_errors.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/model.hpp"
#include "fuzzyq/problem.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace fuzzyq::python {

namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Flags = py::array_t<bool, py::array::c_style | py::array::forcecast>;

// "RuntimeError: boom": the exception's type and text, without the traceback pybind11 adds (the
// traceback stays with the exception, which becomes the InputError's __cause__).
std::string raised(const py::error_already_set& e) {
  const py::object value = e.value();
  const std::string type = e.type() ? py::str(e.type().attr("__name__")).cast<std::string>() : "";
  const std::string text = value ? py::str(value).cast<std::string>() : "";
  return text.empty() ? type : type + ": " + text;
}

// Everything about the model but its functions, as the user gave it (checked by _model_problem).
struct PythonModelSpec {
  std::string name;
  std::size_t state_dim = 0;
  std::size_t action_dim = 0;
  Box bounds;
  double sample_time = 1.0;
  double max_abs_reward = 0.0;
  std::vector<std::string> state_names, action_names;
  std::vector<std::pair<std::string, double>> parameters;
  std::string definition;
  std::size_t batch = 16384;
  // Disturbances: step is then step(X, U, W), W of shape (n, noise.size()).
  std::vector<Noise> noise;
  // The samples the behaviour's fingerprint is taken at (PythonModel::definition): a few centres
  // spread over the grid, each with the first or the last action.
  std::vector<double> probe_x, probe_u;
};

// Up to 8 centres spread over the grid (the k-th at fraction (2k + 1) / 16 of each dimension's
// centres), alternately with the first and the last action.
void set_probes(PythonModelSpec& spec, const std::vector<TriangularPartition>& dims,
                const std::vector<std::vector<double>>& actions) {
  for (std::size_t k = 0; k < 8; ++k) {
    for (const TriangularPartition& p : dims) {
      const std::size_t n = p.centers().size();
      spec.probe_x.push_back(p.centers()[std::min(n - 1, (2 * k + 1) * n / 16)]);
    }
    for (const std::vector<double>& values : actions)
      spec.probe_u.push_back(k % 2 == 0 ? values.front() : values.back());
  }
}

// The model. Every call takes the GIL (the compiler and evaluation call it from worker threads
// that do not hold it); the functions are released with the GIL too.
class PythonModel final : public Model {
 public:
  PythonModel(PythonModelSpec spec, py::function step, py::object goal, py::object rebuild)
      : spec_(std::move(spec)),
        step_(std::move(step)),
        goal_(std::move(goal)),
        rebuild_(std::move(rebuild)) {}
  PythonModel(const PythonModel&) = delete;
  PythonModel& operator=(const PythonModel&) = delete;
  ~PythonModel() override {
    if (!Py_IsInitialized()) {  // at interpreter exit: nothing left to release them to
      step_.release();
      goal_.release();
      rebuild_.release();
      return;
    }
    const py::gil_scoped_acquire gil;
    step_ = py::function();
    goal_ = py::object();
    rebuild_ = py::object();
  }

  // What model_problem was called with, (args, kwargs), for pickling; with the GIL held.
  [[nodiscard]] py::object rebuild() const { return rebuild_; }

  [[nodiscard]] std::string name() const override { return spec_.name; }
  [[nodiscard]] std::size_t state_dim() const override { return spec_.state_dim; }
  [[nodiscard]] std::size_t action_dim() const override { return spec_.action_dim; }
  [[nodiscard]] Box state_bounds() const override { return spec_.bounds; }
  [[nodiscard]] double sample_time() const override { return spec_.sample_time; }
  [[nodiscard]] std::vector<std::string> state_names() const override {
    return spec_.state_names.empty() ? Model::state_names() : spec_.state_names;
  }
  [[nodiscard]] std::vector<std::string> action_names() const override {
    return spec_.action_names.empty() ? Model::action_names() : spec_.action_names;
  }
  [[nodiscard]] std::vector<std::pair<std::string, double>> parameters() const override {
    return spec_.parameters;
  }
  // The given definition (the source text of step and goal, by default) and a fingerprint of what
  // step does: its outputs at the probe samples, FNV-1a 64 of their bytes. The text does not see
  // a closure's or a global's value; the fingerprint does, so a solution of the same text but
  // other behaviour is another model's. Taken on first use (a save or a load), not at creation,
  // so that building a problem calls nothing.
  [[nodiscard]] std::string definition() const override {
    std::call_once(fingerprinted_, [this] {
      const std::size_t n = spec_.probe_x.size() / spec_.state_dim;
      std::vector<double> next(spec_.probe_x.size()), reward(n);
      std::vector<std::uint8_t> terminal(n);
      step_batch(spec_.probe_x, spec_.probe_u, next, reward, terminal);
      std::uint64_t h = 14695981039346656037ULL;
      const auto fold = [&h](const void* data, std::size_t bytes) {
        const auto* b = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < bytes; ++i) {
          h ^= b[i];
          h *= 1099511628211ULL;
        }
      };
      fold(next.data(), next.size() * sizeof(double));
      fold(reward.data(), reward.size() * sizeof(double));
      fold(terminal.data(), terminal.size());
      fingerprint_ =
          fmt::format("\n# behaviour: FNV-1a 64 {:016x} of step at {} probe samples", h, n);
    });
    std::string noise;
    for (const Noise& n : spec_.noise) noise += "\n# noise: " + describe(n);
    return spec_.definition + noise + fingerprint_;
  }
  [[nodiscard]] double max_abs_reward() const override { return spec_.max_abs_reward; }
  [[nodiscard]] std::size_t batch_size() const override { return spec_.batch; }
  [[nodiscard]] std::vector<Noise> noise() const override { return spec_.noise; }

  // A model with disturbances steps at their means here (the nominal model).
  StepOutcome step(std::span<const double> x, std::span<const double> u,
                   std::span<double> next) const override {
    std::vector<double> w;
    for (const Noise& n : spec_.noise) w.push_back(nominal_value(n));
    return step_disturbed(x, u, w, next);
  }
  StepOutcome step_disturbed(std::span<const double> x, std::span<const double> u,
                             std::span<const double> w, std::span<double> next) const override {
    double reward = 0.0;
    std::uint8_t terminal = 0;
    try {
      step_batch_disturbed(x, u, w, next, std::span<double>(&reward, 1),
                           std::span<std::uint8_t>(&terminal, 1));
    } catch (const InputError& e) {
      throw InputError(fmt::format("model '{}' at state [{}] with action [{}]: {}", spec_.name,
                                   fmt::join(x, ", "), fmt::join(u, ", "), e.what()));
    }
    return {reward, terminal != 0};
  }

  void step_batch(std::span<const double> x, std::span<const double> u, std::span<double> next,
                  std::span<double> reward, std::span<std::uint8_t> terminal) const override {
    if (!spec_.noise.empty()) {
      // The nominal model, as step(): each disturbance at its mean.
      std::vector<double> w;
      for (std::size_t i = 0; i < reward.size(); ++i)
        for (const Noise& n : spec_.noise) w.push_back(nominal_value(n));
      step_batch_disturbed(x, u, w, next, reward, terminal);
      return;
    }
    step_batch_disturbed(x, u, {}, next, reward, terminal);
  }

  void step_batch_disturbed(std::span<const double> x, std::span<const double> u,
                            std::span<const double> w, std::span<double> next,
                            std::span<double> reward,
                            std::span<std::uint8_t> terminal) const override {
    const std::size_t n = reward.size(), dx = spec_.state_dim, du = spec_.action_dim;
    const std::size_t dw = spec_.noise.size();
    const char* call = dw == 0 ? "step(X, U)" : "step(X, U, W)";
    const py::gil_scoped_acquire gil;
    // X, U and W are copies the function may keep or change: the compiler's buffers are reused.
    const auto rows_of = [n](std::span<const double> values, std::size_t dims) {
      py::array_t<double> a({n, dims});
      std::memcpy(a.mutable_data(), values.data(), values.size_bytes());
      return a;
    };
    py::object out;
    try {
      out = dw == 0 ? step_(rows_of(x, dx), rows_of(u, du))
                    : step_(rows_of(x, dx), rows_of(u, du), rows_of(w, dw));
    } catch (py::error_already_set& e) {
      const std::string what = raised(e);
      keep_callback_error(e);
      throw InputError(fmt::format("its {} raised {}", call, what));
    }
    const std::string got = py::str(py::type::handle_of(out).attr("__name__"));
    if (!py::isinstance<py::tuple>(out) || (py::len(out) != 2 && py::len(out) != 3)) {
      throw InputError(
          fmt::format("its {} returned a {} where (X_next, R) or (X_next, R, terminal) is expected",
                      call, got));
    }
    const auto parts = out.cast<py::tuple>();
    const Doubles next_rows = array_of<Doubles>(parts[0], "X_next", n, dx);
    const Doubles rewards = array_of<Doubles>(parts[1], "R", n, 0);
    std::memcpy(next.data(), next_rows.data(), next.size_bytes());
    std::memcpy(reward.data(), rewards.data(), reward.size_bytes());
    if (parts.size() == 3) {
      // Floating flags are read as numbers first: NaN is neither terminal nor not, refused at its
      // row rather than cast to true.
      const py::array given = py::array::ensure(parts[2]);
      if (given && given.dtype().kind() == 'f') {
        const Doubles values = array_of<Doubles>(parts[2], "terminal", n, 0);
        for (std::size_t i = 0; i < n; ++i) {
          if (std::isnan(values.data()[i])) {
            throw InputError(fmt::format(
                "its {} returned terminal = nan for the state [{}] under the action [{}]", call,
                fmt::join(x.subspan(i * dx, dx), ", "), fmt::join(u.subspan(i * du, du), ", ")));
          }
        }
      }
      const Flags t = array_of<Flags>(parts[2], "terminal", n, 0);
      for (std::size_t i = 0; i < n; ++i) terminal[i] = t.data()[i] ? 1 : 0;
    } else {
      std::fill(terminal.begin(), terminal.end(), std::uint8_t{0});
    }
  }

  [[nodiscard]] bool has_goal() const override {
    const py::gil_scoped_acquire gil;
    return !goal_.is_none();
  }
  [[nodiscard]] bool in_goal(std::span<const double> x) const override {
    const py::gil_scoped_acquire gil;
    if (goal_.is_none()) return false;
    py::array_t<double> a({std::size_t{1}, x.size()});
    std::memcpy(a.mutable_data(), x.data(), x.size_bytes());
    try {
      return array_of<Flags>(goal_(a), "goal(X)", 1, 0).data()[0];
    } catch (py::error_already_set& e) {
      const std::string what = raised(e);
      keep_callback_error(e);
      throw InputError(fmt::format("model '{}': its goal(X) raised {}", spec_.name, what));
    }
  }

 private:
  // A returned value as an array of n rows (of `dims` columns; 0: a vector), or InputError
  // saying what came back. A (n,) array stands for (n, 1) when dims is 1.
  template <class Array>
  static Array array_of(const py::handle& value, const char* what, std::size_t n,
                        std::size_t dims) {
    Array a;
    try {
      a = Array::ensure(value);
    } catch (py::error_already_set&) {
    }
    if (!a) {
      throw InputError(
          fmt::format("its {} is a {}, not an array of numbers", what,
                      py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>()));
    }
    const auto rows = static_cast<py::ssize_t>(n);
    const bool fits = dims == 0 ? a.ndim() == 1 && a.shape(0) == rows
                                : (a.ndim() == 2 && a.shape(0) == rows &&
                                   a.shape(1) == static_cast<py::ssize_t>(dims)) ||
                                      (dims == 1 && a.ndim() == 1 && a.shape(0) == rows);
    if (!fits) {
      std::string shape;
      for (py::ssize_t k = 0; k < a.ndim(); ++k)
        shape += fmt::format("{}{}", k ? ", " : "", a.shape(k));
      if (a.ndim() == 1) shape += ",";
      throw InputError(dims == 0
                           ? fmt::format("its {} has shape ({}) for {} samples; expected ({},)",
                                         what, shape, n, n)
                           : fmt::format("its {} has shape ({}) for {} samples; expected ({}, {})",
                                         what, shape, n, n, dims));
    }
    return a;
  }

  PythonModelSpec spec_;
  mutable std::once_flag fingerprinted_;
  mutable std::string fingerprint_;
  py::function step_;
  py::object goal_;
  py::object rebuild_;
};

// The partition of one dimension from its centres and its period (None: clamped); the messages
// name the dimension.
TriangularPartition dimension(std::size_t k, std::vector<double> centers,
                              std::optional<double> period) {
  try {
    return period ? TriangularPartition::periodic(std::move(centers), *period)
                  : TriangularPartition(std::move(centers));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("centers[{}]: {}", k, e.what()));
  }
}

// The disturbances from Python: dicts with the keys of a problem file's [[noise]] section.
std::vector<Noise> noise_of(const py::list& given) {
  std::vector<Noise> out;
  for (std::size_t k = 0; k < given.size(); ++k) {
    const std::string where = fmt::format("noise[{}]", k);
    if (!py::isinstance<py::dict>(given[k])) {
      throw std::invalid_argument(
          fmt::format("{}: a dict of name, distribution and its parameters, not a {}", where,
                      py::str(py::type::handle_of(given[k]).attr("__name__")).cast<std::string>()));
    }
    const auto d = given[k].cast<py::dict>();
    Noise n;
    const auto text = [&](const char* key) -> std::string {
      if (!d.contains(key)) throw std::invalid_argument(fmt::format("{}: needs '{}'", where, key));
      return py::str(d[key]).cast<std::string>();
    };
    const auto number = [&](const char* key) -> double {
      if (!d.contains(key)) throw std::invalid_argument(fmt::format("{}: needs '{}'", where, key));
      try {
        return d[key].cast<double>();
      } catch (const py::cast_error&) {
        throw std::invalid_argument(fmt::format("{}.{} = {} is not a number", where, key,
                                                py::repr(d[key]).cast<std::string>()));
      }
    };
    n.name = text("name");
    const std::string dist = text("distribution");
    const auto parsed = parse_noise_distribution(dist);
    if (!parsed) {
      throw std::invalid_argument(fmt::format(
          "{}.distribution = '{}' is not one of normal, uniform, discrete", where, dist));
    }
    n.distribution = *parsed;
    std::vector<std::string> allowed{"name", "distribution"};
    if (n.distribution == NoiseDistribution::normal) {
      n.mean = number("mean");
      n.std = number("std");
      allowed.insert(allowed.end(), {"mean", "std", "samples"});
    } else if (n.distribution == NoiseDistribution::uniform) {
      n.low = number("low");
      n.high = number("high");
      allowed.insert(allowed.end(), {"low", "high", "samples"});
    } else {
      if (!d.contains("values") || !d.contains("probabilities"))
        throw std::invalid_argument(fmt::format("{}: needs 'values' and 'probabilities'", where));
      n.values = d["values"].cast<std::vector<double>>();
      n.probabilities = d["probabilities"].cast<std::vector<double>>();
      allowed.insert(allowed.end(), {"values", "probabilities"});
    }
    if (n.distribution != NoiseDistribution::discrete) {
      if (!d.contains("samples")) {
        throw std::invalid_argument(fmt::format(
            "{}: needs samples = its quadrature nodes (1 to {})", where, kMaxNoiseSamples));
      }
      n.samples = d["samples"].cast<int>();
    }
    for (const auto& [key, value] : d) {
      (void)value;
      const std::string name = py::str(key);
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
        throw std::invalid_argument(fmt::format("{}: unknown key '{}' (known here: {})", where,
                                                name, fmt::join(allowed, ", ")));
      }
    }
    try {
      validate(n);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("{}: {}", where, e.what()));
    }
    for (const Noise& other : out) {
      if (other.name == n.name)
        throw std::invalid_argument(fmt::format("{}: the name '{}' is used twice", where, n.name));
    }
    out.push_back(std::move(n));
  }
  return out;
}

}  // namespace

py::object model_rebuild(const ProblemDefinition& d) {
  const auto* model = dynamic_cast<const PythonModel*>(d.problem.model.get());
  return model != nullptr ? model->rebuild() : py::none();
}

void bind_models(py::module_& m) {
  m.def(
      "_model_problem",
      [](const py::function& step, const std::vector<std::vector<double>>& centers,
         const std::vector<std::optional<double>>& periods,
         const std::vector<std::vector<double>>& actions, double max_abs_reward,
         const std::vector<double>& lower, const std::vector<double>& upper,
         const std::string& name, double sample_time, const py::object& goal,
         const std::vector<std::string>& state_names, const std::vector<std::string>& action_names,
         const std::vector<std::pair<std::string, double>>& parameters,
         const std::string& definition, std::size_t batch, double gamma, double delta, int max_iter,
         double bound, const std::string& serial_order, const std::string& description,
         const std::string& out_of_bounds, const py::object& rebuild, const py::list& noise) {
        const std::size_t d = centers.size();
        if (d == 0) throw std::invalid_argument("centers: at least one state dimension");
        if (periods.size() != d || lower.size() != d || upper.size() != d) {
          throw std::invalid_argument(
              fmt::format("periods and bounds need one entry per state dimension ({})", d));
        }
        const auto names_fit = [](const std::vector<std::string>& names, std::size_t n,
                                  const char* what) {
          if (!names.empty() && names.size() != n) {
            throw std::invalid_argument(
                fmt::format("{}: {} names for {} dimensions", what, names.size(), n));
          }
        };
        names_fit(state_names, d, "state_names");
        names_fit(action_names, actions.size(), "action_names");
        if (!(sample_time > 0.0) || !std::isfinite(sample_time)) {
          throw std::invalid_argument(
              fmt::format("sample_time = {}: must be positive", sample_time));
        }
        if (!(max_abs_reward > 0.0) || !std::isfinite(max_abs_reward)) {
          throw std::invalid_argument(fmt::format(
              "max_abs_reward = {}: must be a positive bound on |reward| over the state bounds "
              "(evaluation's horizon comes from it)",
              max_abs_reward));
        }
        if (batch < 1 || batch > (std::size_t{1} << 24)) {
          throw std::invalid_argument(
              fmt::format("batch = {}: between 1 and {} samples per call", batch, 1 << 24));
        }
        std::vector<TriangularPartition> dims;
        for (std::size_t k = 0; k < d; ++k) {
          dims.push_back(dimension(k, centers[k], periods[k]));
          const auto& c = dims.back().centers();
          if (!(lower[k] <= c.front() && c.back() <= upper[k])) {
            throw std::invalid_argument(
                fmt::format("bounds[{}] = [{}, {}] do not hold the centres (from {} to {})", k,
                            lower[k], upper[k], c.front(), c.back()));
          }
        }
        PythonModelSpec spec{name,
                             d,
                             actions.size(),
                             Box{lower, upper},
                             sample_time,
                             max_abs_reward,
                             state_names,
                             action_names,
                             parameters,
                             definition,
                             batch,
                             noise_of(noise),
                             {},
                             {}};
        set_probes(spec, dims, actions);
        SolverOptions options;
        options.gamma = gamma;
        options.delta = delta;
        options.max_iter = max_iter;
        options.bound = bound;
        options.serial_order = parse_serial_order(serial_order);
        auto d_out = std::make_shared<ProblemDefinition>(ProblemDefinition{
            Problem{name, std::make_shared<PythonModel>(std::move(spec), step, goal, rebuild),
                    ProductPartition(std::move(dims)), ActionGrid(actions),
                    parse_out_of_bounds(out_of_bounds)},
            options,
            description,
            {}});
        validate(d_out->options);
        validate(d_out->problem);
        return d_out;
      },
      "step"_a, "centers"_a, "periods"_a, "actions"_a, "max_abs_reward"_a, "lower"_a, "upper"_a,
      "name"_a, "sample_time"_a, "goal"_a, "state_names"_a, "action_names"_a, "parameters"_a,
      "definition"_a, "batch"_a, "gamma"_a, "delta"_a, "max_iter"_a, "bound"_a, "serial_order"_a,
      "description"_a, "out_of_bounds"_a, "rebuild"_a, "noise"_a = py::list(),
      "The problem of a model written in Python; fuzzyq.model_problem fills in its defaults.");
}

}  // namespace fuzzyq::python
