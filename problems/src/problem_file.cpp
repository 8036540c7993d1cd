// SPDX-License-Identifier: MIT
#include "fuzzyq/problems/problem_file.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/integrators.hpp"
#include "fuzzyq/problems/expression_model.hpp"
#include "fuzzyq/problems/registry.hpp"
#include "fuzzyq/text_file.hpp"

namespace fuzzyq {

ProblemDefinition builtin_definition(std::string_view name) {
  const BuiltinProblem& entry = builtin_problem(name);
  return {make_problem(name), entry.defaults, entry.description, {}};
}

namespace {

// Reads values out of the parsed document, naming the file, the line and the key on every
// mistake.
class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[nodiscard]] InputError error(const toml::node* node, const std::string& key,
                                 const std::string& what) const {
    const std::string where =
        node != nullptr && node->source().begin.line > 0
            ? fmt::format("problem file '{}', line {}", origin_, node->source().begin.line)
            : fmt::format("problem file '{}'", origin_);
    return InputError(fmt::format("{}: {}: {}", where, key, what));
  }

  // Refuses any key of `table` not in `allowed`.
  void only(const toml::table& table, const std::string& path,
            std::initializer_list<std::string_view> allowed) const {
    for (auto&& [k, v] : table) {
      if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end()) {
        throw error(&v, join(path, k.str()),
                    fmt::format("unknown key (known here: {})", fmt::join(allowed, ", ")));
      }
    }
  }

  static std::string join(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : fmt::format("{}.{}", path, key);
  }

  static std::string shown(const toml::node& node) {
    std::ostringstream out;
    out << toml::toml_formatter{node};
    std::string s = out.str();
    return s.size() > 80 ? s.substr(0, 77) + "..." : s;
  }

  [[nodiscard]] double number(const toml::node& n, const std::string& key) const {
    if (const auto i = n.value_exact<std::int64_t>()) return static_cast<double>(*i);
    if (const auto d = n.value_exact<double>()) {
      if (!std::isfinite(*d)) throw error(&n, key, fmt::format("{} is not a finite number", *d));
      return *d;
    }
    throw error(&n, key, fmt::format("expected a number, got {}", shown(n)));
  }

  [[nodiscard]] std::int64_t integer(const toml::node& n, const std::string& key,
                                     std::int64_t min) const {
    const auto i = n.value_exact<std::int64_t>();
    if (!i) throw error(&n, key, fmt::format("expected a whole number, got {}", shown(n)));
    if (*i < min) throw error(&n, key, fmt::format("{} is below the least allowed, {}", *i, min));
    return *i;
  }

  [[nodiscard]] std::string string(const toml::node& n, const std::string& key) const {
    const auto s = n.value_exact<std::string>();
    if (!s) throw error(&n, key, fmt::format("expected a string, got {}", shown(n)));
    return *s;
  }

  [[nodiscard]] bool boolean(const toml::node& n, const std::string& key) const {
    const auto b = n.value_exact<bool>();
    if (!b) throw error(&n, key, fmt::format("expected true or false, got {}", shown(n)));
    return *b;
  }

  [[nodiscard]] const toml::array& array(const toml::node& n, const std::string& key) const {
    const toml::array* a = n.as_array();
    if (a == nullptr) throw error(&n, key, fmt::format("expected an array, got {}", shown(n)));
    return *a;
  }

  [[nodiscard]] const toml::table& table(const toml::node& n, const std::string& key) const {
    const toml::table* t = n.as_table();
    if (t == nullptr) throw error(&n, key, fmt::format("expected a table, got {}", shown(n)));
    return *t;
  }

  [[nodiscard]] std::vector<double> numbers(const toml::node& n, const std::string& key) const {
    std::vector<double> v;
    std::size_t i = 0;
    for (const toml::node& e : array(n, key))
      v.push_back(number(e, fmt::format("{}[{}]", key, i++)));
    return v;
  }

  [[nodiscard]] std::vector<std::string> strings(const toml::node& n,
                                                 const std::string& key) const {
    std::vector<std::string> v;
    std::size_t i = 0;
    for (const toml::node& e : array(n, key))
      v.push_back(string(e, fmt::format("{}[{}]", key, i++)));
    return v;
  }

  // The array of tables under `key` (each table checked by the caller), or none.
  [[nodiscard]] std::vector<const toml::table*> tables(const toml::table& root,
                                                       const std::string& key) const {
    std::vector<const toml::table*> out;
    const toml::node* n = root.get(key);
    if (n == nullptr) return out;
    const toml::array* a = n->as_array();
    if (a == nullptr || !a->is_array_of_tables()) {
      throw error(n, key, fmt::format("expected an array of tables ([[{}]] sections)", key));
    }
    for (const toml::node& e : *a) out.push_back(e.as_table());
    return out;
  }

 private:
  std::string origin_;
};

// What a [[state]] section says about one dimension.
struct StateSection {
  std::string name, unit;
  double lower = 0.0, upper = 0.0;
  bool has_bounds = false;
  ExpressionModel::AfterStep after = ExpressionModel::AfterStep::none;
};

StateSection read_state_names(const Reader& r, const toml::table& t, const std::string& path,
                              bool expression) {
  StateSection s;
  if (const toml::node* n = t.get("name")) s.name = r.string(*n, path + ".name");
  if (const toml::node* n = t.get("unit")) s.unit = r.string(*n, path + ".unit");
  if (const toml::node* n = t.get("bounds")) {
    const std::vector<double> b = r.numbers(*n, path + ".bounds");
    if (b.size() != 2 || !(b[0] < b[1])) {
      throw r.error(
          n, path + ".bounds",
          fmt::format("expected [lower, upper] with lower < upper, got [{}]", fmt::join(b, ", ")));
    }
    s.lower = b[0];
    s.upper = b[1];
    s.has_bounds = true;
  }
  if (const toml::node* n = t.get("after_step")) {
    if (!expression) {
      throw r.error(n, path + ".after_step",
                    "only an expression model's states have after_step (a built-in model "
                    "clips or wraps by itself)");
    }
    const std::string a = r.string(*n, path + ".after_step");
    if (a == "none") {
      s.after = ExpressionModel::AfterStep::none;
    } else if (a == "clip") {
      s.after = ExpressionModel::AfterStep::clip;
    } else if (a == "wrap") {
      s.after = ExpressionModel::AfterStep::wrap;
    } else if (a == "clip_below") {
      s.after = ExpressionModel::AfterStep::clip_below;
    } else if (a == "clip_above") {
      s.after = ExpressionModel::AfterStep::clip_above;
    } else {
      throw r.error(n, path + ".after_step",
                    fmt::format("'{}' is not one of none, clip, clip_below, clip_above, wrap", a));
    }
  }
  return s;
}

// The 1-D partition a [[state]] section asks for, over bounds [lower, upper].
TriangularPartition read_partition(const Reader& r, const toml::table& t, const std::string& path,
                                   double lower, double upper) {
  bool periodic = false;
  double period = upper - lower;
  if (const toml::node* n = t.get("periodic")) periodic = r.boolean(*n, path + ".periodic");
  if (const toml::node* n = t.get("period")) {
    if (!periodic) throw r.error(n, path + ".period", "a period needs periodic = true");
    period = r.number(*n, path + ".period");
    if (!(period > 0.0))
      throw r.error(n, path + ".period", fmt::format("{} is not positive", period));
  }
  const toml::node* centers = t.get("centers");
  const toml::node* lin = t.get("linspace");
  const toml::node* sym = t.get("symlog");
  const int given = (centers != nullptr) + (lin != nullptr) + (sym != nullptr);
  if (given != 1) {
    throw r.error(&t, path,
                  given == 0 ? "give the centers: one of centers = [...], linspace = N or "
                               "symlog = { n = N }"
                             : "give only one of centers, linspace and symlog");
  }
  std::vector<double> c;
  const toml::node* source = centers != nullptr ? centers : lin != nullptr ? lin : sym;
  const std::string key = path + (centers != nullptr ? ".centers"
                                  : lin != nullptr   ? ".linspace"
                                                     : ".symlog");
  try {
    if (centers != nullptr) {
      c = r.numbers(*centers, key);
    } else if (lin != nullptr) {
      const auto n = static_cast<std::size_t>(r.integer(*lin, key, 2));
      if (n > kMaxCentersPerDimension) {
        throw r.error(lin, key,
                      fmt::format("{} centers are more than the {} a dimension may have", n,
                                  kMaxCentersPerDimension));
      }
      if (periodic) {
        c = linspace(lower, lower + period, n + 1);
        c.pop_back();  // lower + period is lower again: the seam is one center
      } else {
        c = linspace(lower, upper, n);
      }
    } else {
      const toml::table& s = r.table(*sym, key);
      r.only(s, key, {"n", "start_power", "end_power"});
      const toml::node* n = s.get("n");
      if (n == nullptr) throw r.error(sym, key, "symlog needs n, the (odd) number of centers");
      const double sp =
          s.get("start_power") ? r.number(*s.get("start_power"), key + ".start_power") : 0.0;
      const double ep =
          s.get("end_power") ? r.number(*s.get("end_power"), key + ".end_power") : 1.0;
      if (lower != -upper) {
        throw r.error(
            sym, key,
            fmt::format("a symmetric grid needs bounds [-b, b], got [{}, {}]", lower, upper));
      }
      const std::int64_t count = r.integer(*n, key + ".n", 3);
      if (count > static_cast<std::int64_t>(kMaxCentersPerDimension)) {
        throw r.error(n, key + ".n",
                      fmt::format("{} centers are more than the {} a dimension may have", count,
                                  kMaxCentersPerDimension));
      }
      c = symmetric_log_grid(static_cast<std::size_t>(count), upper, sp, ep);
    }
    for (std::size_t i = 0; i < c.size(); ++i) {
      const bool inside =
          periodic ? c[i] >= lower && c[i] < lower + period : c[i] >= lower && c[i] <= upper;
      if (!inside) {
        throw std::invalid_argument(fmt::format("center {} = {} lies outside the bounds [{}, {}{}",
                                                i, c[i], lower, periodic ? lower + period : upper,
                                                periodic ? ") of the periodic dimension" : "]"));
      }
    }
    return periodic ? TriangularPartition::periodic(std::move(c), period)
                    : TriangularPartition(std::move(c));
  } catch (const std::invalid_argument& e) {
    if (std::string_view(e.what()).starts_with("problem file")) throw;
    throw r.error(source, key, e.what());
  }
}

// The node of the expression an ExpressionError names ("constants.J", "derivatives[1]", "reward"),
// or the [model] table when the file has no such node.
const toml::node* expression_node(const toml::table& m, const std::string& key) {
  const std::size_t dot = key.find('.');
  const std::size_t bracket = key.find('[');
  if (dot != std::string::npos) {
    if (const toml::table* t =
            m.get(key.substr(0, dot)) ? m.get(key.substr(0, dot))->as_table() : nullptr) {
      if (const toml::node* n = t->get(key.substr(dot + 1))) return n;
    }
  } else if (bracket != std::string::npos) {
    if (const toml::array* a =
            m.get(key.substr(0, bracket)) ? m.get(key.substr(0, bracket))->as_array() : nullptr) {
      const std::size_t i = std::stoul(key.substr(bracket + 1));
      if (i < a->size()) return a->get(i);
    }
  } else if (const toml::node* n = m.get(key)) {
    return n;
  }
  return &m;
}

// One [[noise]] section: a disturbance the expressions name, and its distribution
// (fuzzyq/noise.hpp). Every refusal names the section's key and line.
Noise read_noise(const Reader& r, const toml::table& t, const std::string& path) {
  Noise n;
  const toml::node* name = t.get("name");
  if (name == nullptr) throw r.error(&t, path, "needs a name (the expressions use it)");
  n.name = r.string(*name, path + ".name");
  const toml::node* dist = t.get("distribution");
  if (dist == nullptr) {
    throw r.error(&t, path, "needs distribution = \"normal\", \"uniform\" or \"discrete\"");
  }
  const std::string text = r.string(*dist, path + ".distribution");
  const auto parsed = parse_noise_distribution(text);
  if (!parsed) {
    throw r.error(dist, path + ".distribution",
                  fmt::format("'{}' is not one of normal, uniform, discrete", text));
  }
  n.distribution = *parsed;
  const auto key = [&](const char* k) { return path + "." + k; };
  const auto needed = [&](const char* k) -> const toml::node& {
    const toml::node* v = t.get(k);
    if (v == nullptr) throw r.error(&t, path, fmt::format("a {} distribution needs '{}'", text, k));
    return *v;
  };
  switch (n.distribution) {
    case NoiseDistribution::normal:
      r.only(t, path, {"name", "distribution", "mean", "std", "samples"});
      n.mean = r.number(needed("mean"), key("mean"));
      n.std = r.number(needed("std"), key("std"));
      if (n.std < 0.0)
        throw r.error(t.get("std"), key("std"), fmt::format("{} is negative", n.std));
      break;
    case NoiseDistribution::uniform:
      r.only(t, path, {"name", "distribution", "low", "high", "samples"});
      n.low = r.number(needed("low"), key("low"));
      n.high = r.number(needed("high"), key("high"));
      if (!(n.low <= n.high)) {
        throw r.error(t.get("high"), key("high"),
                      fmt::format("{} is below low = {}", n.high, n.low));
      }
      break;
    case NoiseDistribution::discrete: {
      r.only(t, path, {"name", "distribution", "values", "probabilities"});
      n.values = r.numbers(needed("values"), key("values"));
      n.probabilities = r.numbers(needed("probabilities"), key("probabilities"));
      const toml::node* probs = t.get("probabilities");
      if (n.values.empty())
        throw r.error(t.get("values"), key("values"), "needs at least one value");
      if (n.values.size() != n.probabilities.size()) {
        throw r.error(probs, key("probabilities"),
                      fmt::format("{} probabilities for {} values: one per value",
                                  n.probabilities.size(), n.values.size()));
      }
      for (std::size_t i = 0; i < n.probabilities.size(); ++i) {
        if (n.probabilities[i] < 0.0) {
          throw r.error(probs, fmt::format("{}[{}]", key("probabilities"), i),
                        fmt::format("{} is negative", n.probabilities[i]));
        }
      }
      break;
    }
  }
  if (n.distribution != NoiseDistribution::discrete) {
    if (const toml::node* v = t.get("samples")) {
      const std::int64_t k = r.integer(*v, key("samples"), 1);
      if (k > kMaxNoiseSamples) {
        throw r.error(
            v, key("samples"),
            fmt::format("{} is above the {} nodes a disturbance may have", k, kMaxNoiseSamples));
      }
      n.samples = static_cast<int>(k);
    } else {
      throw r.error(&t, path,
                    fmt::format("a {} distribution needs samples = its quadrature nodes (1 to {})",
                                text, kMaxNoiseSamples));
    }
  }
  try {
    validate(n);
  } catch (const std::invalid_argument& e) {
    throw r.error(&t, path, e.what());
  }
  return n;
}

ExpressionModel::Spec read_expression_model(const Reader& r, const toml::table& m,
                                            ExpressionModel::Kind kind) {
  ExpressionModel::Spec spec;
  spec.kind = kind;
  const char* dyn_key = kind == ExpressionModel::Kind::ode ? "derivatives" : "next";
  r.only(m, "model",
         kind == ExpressionModel::Kind::ode
             ? std::initializer_list<std::string_view>{"kind", "name", "sample_time", "integrator",
                                                       "substeps", "rel_tol", "abs_tol", "max_step",
                                                       "initial_step", "norm_control", "outputs",
                                                       "constants", "variables", "derivatives",
                                                       "reward", "terminal", "goal",
                                                       "max_abs_reward", "out_of_bounds"}
             : std::initializer_list<std::string_view>{"kind", "name", "sample_time", "constants",
                                                       "variables", "next", "reward", "terminal",
                                                       "goal", "max_abs_reward", "out_of_bounds"});
  const auto required = [&](const char* key) -> const toml::node& {
    const toml::node* n = m.get(key);
    if (n == nullptr) {
      throw r.error(
          &m, "model",
          fmt::format("an expression model of kind '{}' needs '{}'", to_string(kind), key));
    }
    return *n;
  };
  if (const toml::node* n = m.get("name")) spec.name = r.string(*n, "model.name");
  spec.sample_time = r.number(required("sample_time"), "model.sample_time");
  if (!(spec.sample_time > 0.0))
    throw r.error(m.get("sample_time"), "model.sample_time", "must be positive");
  if (const toml::node* n = m.get("integrator")) {
    const std::string i = r.string(*n, "model.integrator");
    if (i == "rk4") {
      spec.integrator = ExpressionModel::Integrator::rk4;
    } else if (i == "dopri5") {
      spec.integrator = ExpressionModel::Integrator::dopri5;
    } else if (i == "ode45") {
      spec.integrator = ExpressionModel::Integrator::ode45;
    } else {
      throw r.error(n, "model.integrator", fmt::format("'{}' is not one of rk4, dopri5, ode45", i));
    }
  }
  if (const toml::node* n = m.get("substeps")) {
    if (spec.integrator != ExpressionModel::Integrator::rk4)
      throw r.error(n, "model.substeps", "substeps belong to integrator = \"rk4\"");
    spec.substeps = static_cast<std::size_t>(r.integer(*n, "model.substeps", 1));
    if (spec.substeps > kMaxRk4Substeps) {
      throw r.error(n, "model.substeps",
                    fmt::format("{} is above the {} steps per sample time an integration may take",
                                spec.substeps, kMaxRk4Substeps));
    }
  }
  for (const char* key : {"rel_tol", "abs_tol"}) {
    if (const toml::node* n = m.get(key)) {
      if (spec.integrator == ExpressionModel::Integrator::rk4) {
        throw r.error(n, fmt::format("model.{}", key),
                      "tolerances belong to integrator = \"dopri5\" or \"ode45\"");
      }
      const double v = r.number(*n, fmt::format("model.{}", key));
      const double least = std::string_view(key) == "rel_tol" ? kMinRelTol : kMinAbsTol;
      if (!(v >= least)) {
        throw r.error(
            n, fmt::format("model.{}", key),
            fmt::format("{} is below {:.3g}, the finest double precision can honour", v, least));
      }
      (std::string_view(key) == "rel_tol" ? spec.rel_tol : spec.abs_tol) = v;
    }
  }
  // ode45's own settings, odeset's names in snake case.
  const auto ode45_key = [&](const char* key) -> const toml::node* {
    const toml::node* n = m.get(key);
    if (n != nullptr && spec.integrator != ExpressionModel::Integrator::ode45) {
      throw r.error(n, fmt::format("model.{}", key),
                    fmt::format("{} belongs to integrator = \"ode45\"", key));
    }
    return n;
  };
  for (const char* key : {"max_step", "initial_step"}) {
    if (const toml::node* n = ode45_key(key)) {
      const double v = r.number(*n, fmt::format("model.{}", key));
      if (!(v > 0.0)) throw r.error(n, fmt::format("model.{}", key), "must be a positive time");
      (std::string_view(key) == "max_step" ? spec.ode45.max_step : spec.ode45.initial_step) = v;
    }
  }
  if (const toml::node* n = ode45_key("norm_control"))
    spec.ode45.norm_control = r.boolean(*n, "model.norm_control");
  if (const toml::node* n = ode45_key("outputs")) {
    spec.ode45.outputs = static_cast<std::size_t>(r.integer(*n, "model.outputs", 1));
    if (spec.ode45.outputs > 1000)
      throw r.error(n, "model.outputs", fmt::format("{} is above 1000", spec.ode45.outputs));
  }
  // Constants and variables in the order written: each may use those above it.
  const auto ordered_table = [&](const char* key) {
    std::vector<std::pair<std::string, std::string>> out;
    const toml::node* n = m.get(key);
    if (n == nullptr) return out;
    const std::string path = fmt::format("model.{}", key);
    const toml::table& c = r.table(*n, path);
    std::vector<std::pair<const toml::node*, std::string>> ordered;
    for (auto&& [k, v] : c) ordered.emplace_back(&v, std::string(k.str()));
    std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) {
      const auto& x = a.first->source().begin;
      const auto& y = b.first->source().begin;
      return x.line != y.line ? x.line < y.line : x.column < y.column;
    });
    for (const auto& [v, name] : ordered) {
      const std::string item = path + "." + name;
      const bool number_ok = std::string_view(key) == "constants";
      const std::string text =
          v->is_string() || !number_ok ? r.string(*v, item) : fmt::format("{}", r.number(*v, item));
      out.emplace_back(name, text);
    }
    return out;
  };
  spec.constants = ordered_table("constants");
  spec.variables = ordered_table("variables");
  spec.dynamics = r.strings(required(dyn_key), fmt::format("model.{}", dyn_key));
  spec.reward = r.string(required("reward"), "model.reward");
  if (const toml::node* n = m.get("terminal")) spec.terminal = r.string(*n, "model.terminal");
  if (const toml::node* n = m.get("goal")) spec.goal = r.string(*n, "model.goal");
  spec.max_abs_reward = r.number(required("max_abs_reward"), "model.max_abs_reward");
  if (!(spec.max_abs_reward > 0.0)) {
    throw r.error(m.get("max_abs_reward"), "model.max_abs_reward",
                  "must be positive: a bound on |reward|, from which evaluation sets its horizon");
  }
  return spec;
}

}  // namespace

namespace {
ProblemDefinition parse_problem_text(std::string_view text, const std::string& origin);
}  // namespace

ProblemDefinition parse_problem_file(std::string_view text, const std::string& origin) {
  try {
    return parse_problem_text(text, origin);
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    // Whatever a model's factory or a check below the reader refuses is still this file's fault.
    throw InputError(fmt::format("problem file '{}': {}", origin, e.what()));
  }
}

namespace {
ProblemDefinition parse_problem_text(std::string_view text, const std::string& origin) {
  const Reader r(origin);
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(
        fmt::format("problem file '{}', line {}, column {}: not valid TOML: {}", origin,
                    e.source().begin.line, e.source().begin.column, e.description()));
  }
  r.only(root, "", {"description", "model", "state", "action", "noise", "solver"});
  SolverOptions options;
  std::vector<Variant> variants;
  std::string description;
  if (const toml::node* n = root.get("description")) description = r.string(*n, "description");
  const toml::node* model_node = root.get("model");
  if (model_node == nullptr) throw r.error(nullptr, "model", "the [model] section is missing");
  const toml::table& m = r.table(*model_node, "model");
  const std::vector<const toml::table*> states = r.tables(root, "state");
  const std::vector<const toml::table*> actions = r.tables(root, "action");
  for (std::size_t k = 0; k < states.size(); ++k) {
    r.only(*states[k], fmt::format("state[{}]", k),
           {"name", "unit", "bounds", "centers", "linspace", "symlog", "periodic", "period",
            "after_step"});
  }
  for (std::size_t j = 0; j < actions.size(); ++j)
    r.only(*actions[j], fmt::format("action[{}]", j), {"name", "unit", "values"});

  // The model, and the bounds, names and default partition and actions that come with it.
  const bool expression = m.get("kind") != nullptr;
  std::shared_ptr<const Model> model;
  std::optional<Problem> defaults;
  std::vector<StateSection> sections;
  for (std::size_t k = 0; k < states.size(); ++k)
    sections.push_back(read_state_names(r, *states[k], fmt::format("state[{}]", k), expression));
  if (expression) {
    const std::string kind = r.string(*m.get("kind"), "model.kind");
    if (kind != "ode" && kind != "map") {
      throw r.error(m.get("kind"), "model.kind", fmt::format("'{}' is not one of ode, map", kind));
    }
    ExpressionModel::Spec spec = read_expression_model(
        r, m, kind == "ode" ? ExpressionModel::Kind::ode : ExpressionModel::Kind::map);
    if (states.empty())
      throw r.error(&root, "state", "an expression model needs [[state]] sections");
    if (actions.empty())
      throw r.error(&root, "action", "an expression model needs [[action]] sections");
    for (std::size_t k = 0; k < states.size(); ++k) {
      const std::string path = fmt::format("state[{}]", k);
      if (sections[k].name.empty())
        throw r.error(states[k], path, "needs a name (the expressions use it)");
      if (!sections[k].has_bounds) throw r.error(states[k], path, "needs bounds = [lower, upper]");
      spec.state_names.push_back(sections[k].name);
      spec.state_units.push_back(sections[k].unit);
      spec.bounds.lower.push_back(sections[k].lower);
      spec.bounds.upper.push_back(sections[k].upper);
      spec.after_step.push_back(sections[k].after);
    }
    for (std::size_t j = 0; j < actions.size(); ++j) {
      const std::string path = fmt::format("action[{}]", j);
      const toml::node* n = actions[j]->get("name");
      if (n == nullptr) throw r.error(actions[j], path, "needs a name (the expressions use it)");
      spec.action_names.push_back(r.string(*n, path + ".name"));
      const toml::node* u = actions[j]->get("unit");
      spec.action_units.push_back(u != nullptr ? r.string(*u, path + ".unit") : std::string());
    }
    // The disturbances, whose names may not be any other name the expressions see.
    const std::vector<const toml::table*> noise = r.tables(root, "noise");
    for (std::size_t k = 0; k < noise.size(); ++k) {
      const std::string path = fmt::format("noise[{}]", k);
      Noise n = read_noise(r, *noise[k], path);
      std::vector<std::string> taken = spec.state_names;
      taken.insert(taken.end(), spec.action_names.begin(), spec.action_names.end());
      for (const auto& [c, text] : spec.constants) taken.push_back(c);
      for (const auto& [v, text] : spec.variables) taken.push_back(v);
      for (const Noise& other : spec.noise) taken.push_back(other.name);
      if (std::find(taken.begin(), taken.end(), n.name) != taken.end()) {
        throw r.error(noise[k]->get("name"), path + ".name",
                      fmt::format("'{}' is already the name of a state, action, constant, "
                                  "variable or disturbance",
                                  n.name));
      }
      spec.noise.push_back(std::move(n));
    }
    if (spec.dynamics.size() != spec.state_names.size()) {
      const char* key = spec.kind == ExpressionModel::Kind::ode ? "derivatives" : "next";
      throw r.error(m.get(key), fmt::format("model.{}", key),
                    fmt::format("{} expressions for {} states ({}): one per state, in order",
                                spec.dynamics.size(), spec.state_names.size(),
                                fmt::join(spec.state_names, ", ")));
    }
    try {
      model = std::make_shared<ExpressionModel>(std::move(spec));
    } catch (const ExpressionError& e) {
      throw r.error(expression_node(m, e.key()), "model." + e.key(), e.what());
    } catch (const std::invalid_argument& e) {
      throw r.error(model_node, "model", e.what());
    }
  } else {
    r.only(m, "model", {"name", "parameters", "out_of_bounds"});
    if (const toml::node* n = root.get("noise")) {
      throw r.error(n, "noise",
                    "[[noise]] sections belong to a model of expressions (kind = \"ode\" or "
                    "\"map\"), whose expressions name the disturbances");
    }
    const toml::node* n = m.get("name");
    if (n == nullptr) {
      throw r.error(model_node, "model",
                    fmt::format("needs name = one of the built-in problems ({}), or kind = \"ode\" "
                                "or \"map\" for a model of expressions",
                                fmt::join(problem_names(), ", ")));
    }
    const std::string name = r.string(*n, "model.name");
    const BuiltinProblem* entry = nullptr;
    try {
      entry = &builtin_problem(name);
    } catch (const std::invalid_argument& e) {
      throw r.error(n, "model.name", e.what());
    }
    ParameterValues overrides;
    const toml::node* params = m.get("parameters");
    if (params != nullptr) {
      for (auto&& [k, v] : r.table(*params, "model.parameters")) {
        overrides[std::string(k.str())] = r.number(v, fmt::format("model.parameters.{}", k.str()));
      }
    }
    try {
      defaults = make_problem(name, overrides);
    } catch (const std::invalid_argument& e) {
      throw r.error(params != nullptr ? params : n, "model.parameters", e.what());
    }
    model = defaults->model;
    options = entry->defaults;
    if (description.empty()) description = entry->description;
  }

  // The partition: from the file when it has [[state]] sections, else the built-in default.
  const std::size_t d = model->state_dim();
  const auto names = model->state_names();
  const auto units = model->state_units();
  const Box bounds = model->state_bounds();
  std::optional<ProductPartition> partition;
  if (states.empty()) {
    partition = defaults->partition;
  } else {
    if (states.size() != d) {
      throw r.error(states.front(), "state",
                    fmt::format("{} [[state]] sections for a model of {} states ({})",
                                states.size(), d, fmt::join(names, ", ")));
    }
    std::vector<TriangularPartition> dims;
    for (std::size_t k = 0; k < d; ++k) {
      const std::string path = fmt::format("state[{}]", k);
      const StateSection& s = sections[k];
      if (!expression && !s.name.empty() && s.name != names[k]) {
        throw r.error(states[k], path + ".name",
                      fmt::format("'{}', but state {} of model '{}' is '{}'", s.name, k,
                                  model->name(), names[k]));
      }
      if (!expression && !s.unit.empty() && s.unit != units[k]) {
        throw r.error(states[k], path + ".unit",
                      fmt::format("'{}', but state '{}' of model '{}' is in '{}'", s.unit, names[k],
                                  model->name(), units[k]));
      }
      const double lo = s.has_bounds ? s.lower : bounds.lower[k];
      const double hi = s.has_bounds ? s.upper : bounds.upper[k];
      dims.push_back(read_partition(r, *states[k], path, lo, hi));
    }
    partition = ProductPartition(std::move(dims));
  }

  // The actions: from the file when it has [[action]] sections, else the built-in default.
  std::optional<ActionGrid> grid;
  if (actions.empty()) {
    grid = defaults->actions;
  } else {
    if (actions.size() != model->action_dim()) {
      throw r.error(
          actions.front(), "action",
          fmt::format("{} [[action]] sections for a model of {} action components ({})",
                      actions.size(), model->action_dim(), fmt::join(model->action_names(), ", ")));
    }
    std::vector<std::vector<double>> values;
    const auto action_names = model->action_names();
    for (std::size_t j = 0; j < actions.size(); ++j) {
      const std::string path = fmt::format("action[{}]", j);
      if (!expression) {
        if (const toml::node* n = actions[j]->get("name")) {
          const std::string name = r.string(*n, path + ".name");
          if (name != action_names[j]) {
            throw r.error(n, path + ".name",
                          fmt::format("'{}', but action {} of model '{}' is '{}'", name, j,
                                      model->name(), action_names[j]));
          }
        }
      }
      const toml::node* v = actions[j]->get("values");
      if (v == nullptr) throw r.error(actions[j], path, "needs values = [...]");
      values.push_back(r.numbers(*v, path + ".values"));
      if (values.back().empty()) throw r.error(v, path + ".values", "the action set is empty");
    }
    try {
      grid = ActionGrid(std::move(values));
    } catch (const std::invalid_argument& e) {
      throw r.error(actions.front(), "action", e.what());
    }
  }

  // Solver settings: the built-in problem's unless the file says.
  if (const toml::node* n = root.get("solver")) {
    const toml::table& s = r.table(*n, "solver");
    r.only(s, "solver", {"gamma", "delta", "max_iter", "bound", "serial_order", "variant"});
    if (const toml::node* g = s.get("gamma")) options.gamma = r.number(*g, "solver.gamma");
    if (const toml::node* g = s.get("delta")) options.delta = r.number(*g, "solver.delta");
    if (const toml::node* g = s.get("max_iter")) {
      const std::int64_t it = r.integer(*g, "solver.max_iter", 1);
      if (it > 100000000) throw r.error(g, "solver.max_iter", fmt::format("{} is above 1e8", it));
      options.max_iter = static_cast<int>(it);
    }
    if (const toml::node* g = s.get("bound")) {
      options.bound = r.number(*g, "solver.bound");
      if (options.bound < 0.0) {
        throw r.error(g, "solver.bound",
                      fmt::format("{} is negative (0 turns the bound off)", options.bound));
      }
    }
    if (const toml::node* g = s.get("serial_order")) {
      try {
        options.serial_order = parse_serial_order(r.string(*g, "solver.serial_order"));
      } catch (const InputError&) {
        throw;
      } catch (const std::invalid_argument& e) {
        throw r.error(g, "solver.serial_order", e.what());
      }
    }
    if (const toml::node* g = s.get("variant")) {
      try {
        variants = parse_variants(r.string(*g, "solver.variant"));
      } catch (const InputError&) {
        throw;
      } catch (const std::invalid_argument& e) {
        throw r.error(g, "solver.variant", e.what());
      }
    }
    try {
      validate(options);
    } catch (const std::invalid_argument& e) {
      throw r.error(n, "solver", e.what());
    }
  }
  ProblemDefinition def{Problem{model->name(), model, std::move(*partition), std::move(*grid)},
                        options, std::move(description), std::move(variants)};
  if (const toml::node* n = m.get("out_of_bounds")) {
    try {
      def.problem.out_of_bounds = parse_out_of_bounds(r.string(*n, "model.out_of_bounds"));
    } catch (const std::invalid_argument& e) {
      throw r.error(n, "model.out_of_bounds", e.what());
    }
  }
  try {
    validate(def.problem);
  } catch (const std::invalid_argument& e) {
    throw r.error(nullptr, "problem", e.what());
  }
  return def;
}
}  // namespace

ProblemDefinition load_problem_file(const std::filesystem::path& path) {
  const std::string text = read_text_file(path, kMaxProblemFileBytes, "problem file");
  return parse_problem_file(text, path.string());
}

namespace {

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// Shortest text that reads back as the same double; TOML takes 5 as an integer, which the reader
// accepts as a number.
std::string number_text(double v) { return fmt::format("{}", v); }

// A constant as the file gave it: a number as a TOML number (the reader keeps a number as its
// shortest text, so the text reads back as the same constant), an expression as a string.
std::string constant_text(const std::string& text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  bool number = ec == std::errc() && end == text.data() + text.size() && std::isfinite(v) &&
                number_text(v) == text;
  // Without '.' or an exponent TOML reads an integer: "-0" would come back as "0".
  if (number && text.find_first_of(".eE") == std::string::npos)
    number =
        std::abs(v) < 1e15 && number_text(static_cast<double>(static_cast<long long>(v))) == text;
  return number ? text : toml_string(text);
}

std::string numbers_text(const std::vector<double>& v) {
  std::vector<std::string> parts;
  for (double x : v) parts.push_back(number_text(x));
  return fmt::format("[{}]", fmt::join(parts, ", "));
}

}  // namespace

std::string to_problem_file(const ProblemDefinition& def) {
  const Problem& p = def.problem;
  const Model& m = *p.model;
  const auto* expr = dynamic_cast<const ExpressionModel*>(&m);
  std::string out = "# The resolved problem: every parameter, center and action written out.\n";
  if (!def.description.empty())
    out += fmt::format("description = {}\n", toml_string(def.description));
  out += "\n[model]\n";
  if (p.out_of_bounds != OutOfBounds::warn)
    out += fmt::format("out_of_bounds = {}\n", toml_string(to_string(p.out_of_bounds)));
  if (expr != nullptr) {
    const ExpressionModel::Spec& s = expr->spec();
    out += fmt::format("kind = {}\nname = {}\nsample_time = {}\n", toml_string(to_string(s.kind)),
                       toml_string(s.name), number_text(s.sample_time));
    if (s.kind == ExpressionModel::Kind::ode) {
      out += fmt::format("integrator = {}\n", toml_string(to_string(s.integrator)));
      if (s.integrator == ExpressionModel::Integrator::rk4) {
        out += fmt::format("substeps = {}\n", s.substeps);
      } else {
        out += fmt::format("rel_tol = {}\nabs_tol = {}\n", number_text(s.rel_tol),
                           number_text(s.abs_tol));
      }
      if (s.integrator == ExpressionModel::Integrator::ode45) {
        const Ode45Options& o = s.ode45;
        if (o.max_step) out += fmt::format("max_step = {}\n", number_text(*o.max_step));
        if (o.initial_step) out += fmt::format("initial_step = {}\n", number_text(*o.initial_step));
        out += fmt::format("norm_control = {}\noutputs = {}\n", o.norm_control, o.outputs);
      }
    }
    std::vector<std::string> dyn;
    for (const auto& e : s.dynamics) dyn.push_back(toml_string(e));
    out += fmt::format("{} = [{}]\nreward = {}\n",
                       s.kind == ExpressionModel::Kind::ode ? "derivatives" : "next",
                       fmt::join(dyn, ", "), toml_string(s.reward));
    if (!s.terminal.empty()) out += fmt::format("terminal = {}\n", toml_string(s.terminal));
    if (!s.goal.empty()) out += fmt::format("goal = {}\n", toml_string(s.goal));
    out += fmt::format("max_abs_reward = {}\n", number_text(s.max_abs_reward));
    if (!s.constants.empty()) {
      out += "\n[model.constants]\n";
      for (const auto& [name, text] : s.constants)
        out += fmt::format("{} = {}\n", name, constant_text(text));
    }
    if (!s.variables.empty()) {
      out += "\n[model.variables]\n";
      for (const auto& [name, text] : s.variables)
        out += fmt::format("{} = {}\n", name, toml_string(text));
    }
  } else {
    const BuiltinProblem* entry = nullptr;
    for (const BuiltinProblem& b : builtin_problems()) {
      if (b.name == m.name()) entry = &b;
    }
    if (entry == nullptr) {
      throw std::invalid_argument(fmt::format(
          "model '{}' is neither a built-in problem nor a model of expressions: a problem file "
          "cannot rebuild it",
          m.name()));
    }
    out += fmt::format("name = {}\n\n[model.parameters]\n", toml_string(m.name()));
    for (const auto& [name, value] : m.parameters())
      out += fmt::format("{} = {}\n", name, number_text(value));
  }
  const auto names = m.state_names();
  const auto units = m.state_units();
  const Box bounds = m.state_bounds();
  for (std::size_t k = 0; k < p.partition.dims(); ++k) {
    const TriangularPartition& d = p.partition.dim(k);
    out += fmt::format("\n[[state]]\nname = {}\n", toml_string(names[k]));
    if (!units[k].empty()) out += fmt::format("unit = {}\n", toml_string(units[k]));
    // Bounds that hold the centers: the model's where they do (an expression model's always
    // do: they are its clip and wrap bounds), else the centers' own range.
    double lo = bounds.lower[k], hi = bounds.upper[k];
    const double last = d.is_periodic() ? d.centers().front() + d.period() : d.centers().back();
    if (expr == nullptr && !(lo <= d.centers().front() && last <= hi)) {
      lo = d.centers().front();
      hi = last;
    }
    out += fmt::format("bounds = [{}, {}]\n", number_text(lo), number_text(hi));
    if (expr != nullptr && expr->spec().after_step[k] != ExpressionModel::AfterStep::none)
      out += fmt::format("after_step = {}\n", toml_string(to_string(expr->spec().after_step[k])));
    if (d.is_periodic())
      out += fmt::format("periodic = true\nperiod = {}\n", number_text(d.period()));
    out += fmt::format("centers = {}\n", numbers_text(d.centers()));
  }
  const auto action_names = m.action_names();
  const auto action_units = m.action_units();
  for (std::size_t j = 0; j < p.actions.dims(); ++j) {
    out += fmt::format("\n[[action]]\nname = {}\n", toml_string(action_names[j]));
    if (!action_units[j].empty()) out += fmt::format("unit = {}\n", toml_string(action_units[j]));
    out += fmt::format("values = {}\n", numbers_text(p.actions.values()[j]));
  }
  for (const Noise& n : m.noise()) {
    out += fmt::format("\n[[noise]]\nname = {}\ndistribution = {}\n", toml_string(n.name),
                       toml_string(to_string(n.distribution)));
    switch (n.distribution) {
      case NoiseDistribution::normal:
        out += fmt::format("mean = {}\nstd = {}\nsamples = {}\n", number_text(n.mean),
                           number_text(n.std), n.samples);
        break;
      case NoiseDistribution::uniform:
        out += fmt::format("low = {}\nhigh = {}\nsamples = {}\n", number_text(n.low),
                           number_text(n.high), n.samples);
        break;
      case NoiseDistribution::discrete:
        out += fmt::format("values = {}\nprobabilities = {}\n", numbers_text(n.values),
                           numbers_text(n.probabilities));
        break;
    }
  }
  out += fmt::format(
      "\n[solver]\ngamma = {}\ndelta = {}\nmax_iter = {}\nbound = {}\nserial_order = {}\n",
      number_text(def.options.gamma), number_text(def.options.delta), def.options.max_iter,
      number_text(def.options.bound), toml_string(to_string(def.options.serial_order)));
  if (!def.variants.empty())
    out += fmt::format("variant = {}\n", toml_string(variants_text(def.variants)));
  return out;
}

}  // namespace fuzzyq
