// SPDX-License-Identifier: MIT
#include "fuzzyq/problems/expression_model.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <muParser.h>
#include <tbb/enumerable_thread_specific.h>
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string_view>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/integrators.hpp"
#include "fuzzyq/state_limits.hpp"

namespace fuzzyq {

const char* to_string(ExpressionModel::Kind kind) noexcept {
  return kind == ExpressionModel::Kind::ode ? "ode" : "map";
}
const char* to_string(ExpressionModel::Integrator integrator) noexcept {
  switch (integrator) {
    case ExpressionModel::Integrator::rk4:
      return "rk4";
    case ExpressionModel::Integrator::dopri5:
      return "dopri5";
    case ExpressionModel::Integrator::ode45:
      return "ode45";
  }
  return "rk4";
}
const char* to_string(ExpressionModel::AfterStep after) noexcept {
  switch (after) {
    case ExpressionModel::AfterStep::none:
      return "none";
    case ExpressionModel::AfterStep::clip:
      return "clip";
    case ExpressionModel::AfterStep::wrap:
      return "wrap";
    case ExpressionModel::AfterStep::clip_below:
      return "clip_below";
    case ExpressionModel::AfterStep::clip_above:
      return "clip_above";
  }
  return "none";
}

namespace {

// muParser's DefineVar, its refusals (a name that is one of its functions or constants, such as
// sin or _pi: fuzz_problem_file found one escaping as mu::ParserError) as std::invalid_argument.
void define_variable(mu::Parser& p, const std::string& name, double* where) {
  try {
    p.DefineVar(name, where);
  } catch (const mu::Parser::exception_type& e) {
    throw std::invalid_argument(fmt::format(
        "the name '{}' cannot be a variable: {} (muParser's functions and constants are taken)",
        name, e.GetMsg()));
  }
}

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

// Which names an expression may use.
enum Scope : unsigned {
  kState = 1,
  kAction = 2,
  kNext = 4,
  kConstant = 8,
  kVariable = 16,           // every variable before the expression (or all of them)
  kStateOnlyVariable = 32,  // only the variables that use no action (the goal's)
  kNoise = 64,
};

std::string next_name(const std::string& state) { return "next_" + state; }

// Whether `text` holds muParser's assignment operator: an '=' that is not part of ==, <=, >= or
// !=. An assignment would overwrite a state or a constant from inside an expression.
bool has_assignment(std::string_view text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '=') continue;
    const char before = i > 0 ? text[i - 1] : ' ';
    const char after = i + 1 < text.size() ? text[i + 1] : ' ';
    if (after == '=') {
      ++i;  // ==
      continue;
    }
    if (before != '<' && before != '>' && before != '!') return true;
  }
  return false;
}

// The key a problem file gives the i-th expression of the dynamics.
std::string dynamics_key(ExpressionModel::Kind kind, std::size_t i) {
  return fmt::format("{}[{}]", kind == ExpressionModel::Kind::ode ? "derivatives" : "next", i);
}

}  // namespace

// One thread's parsers, bound by pointer to its own slots: x, u, next x, constants, variables,
// disturbances.
struct ExpressionModel::Evaluator {
  std::vector<double> vars;
  std::size_t d, m, c, v;
  std::vector<std::unique_ptr<mu::Parser>> variables;
  std::vector<bool> variable_uses_action;
  std::vector<std::unique_ptr<mu::Parser>> dynamics;
  std::unique_ptr<mu::Parser> reward, terminal, goal;

  Evaluator(const Spec& s, const std::vector<double>& constants)
      : vars(2 * s.state_names.size() + s.action_names.size() + constants.size() +
             s.variables.size() + s.noise.size()),
        d(s.state_names.size()),
        m(s.action_names.size()),
        c(constants.size()),
        v(s.variables.size()) {
    std::copy(constants.begin(), constants.end(), vars.begin() + static_cast<long>(2 * d + m));
    for (std::size_t i = 0; i < s.variables.size(); ++i) {
      const auto& [name, text] = s.variables[i];
      variables.push_back(
          make(s, "variables." + name, text, kState | kAction | kConstant | kVariable | kNoise, i));
      // A variable uses the actions when it names one (or a disturbance, which acts at a step),
      // or a variable that does.
      bool uses = false;
      for (const auto& [used, where] : variables.back()->GetUsedVar()) {
        (void)where;
        for (const auto& a : s.action_names) uses = uses || used == a;
        for (const auto& n : s.noise) uses = uses || used == n.name;
        for (std::size_t j = 0; j < i; ++j)
          uses = uses || (used == s.variables[j].first && variable_uses_action[j]);
      }
      variable_uses_action.push_back(uses);
    }
    const std::size_t all = s.variables.size();
    for (std::size_t i = 0; i < s.dynamics.size(); ++i) {
      dynamics.push_back(make(s, dynamics_key(s.kind, i), s.dynamics[i],
                              kState | kAction | kConstant | kVariable | kNoise, all));
    }
    reward =
        make(s, "reward", s.reward, kState | kAction | kNext | kConstant | kVariable | kNoise, all);
    if (!s.terminal.empty()) {
      terminal = make(s, "terminal", s.terminal,
                      kState | kAction | kNext | kConstant | kVariable | kNoise, all);
    }
    if (!s.goal.empty())
      goal = make(s, "goal", s.goal, kState | kConstant | kStateOnlyVariable, all);
  }

  double* x() { return vars.data(); }
  double* u() { return vars.data() + d; }
  double* next() { return vars.data() + d + m; }
  double* variable(std::size_t i) { return vars.data() + 2 * d + m + c + i; }
  double* noise() { return vars.data() + 2 * d + m + c + v; }

  // The variables at the current x and u, in order; only those without actions for the goal.
  void update_variables(bool with_actions) {
    for (std::size_t i = 0; i < variables.size(); ++i) {
      if (with_actions || !variable_uses_action[i]) *variable(i) = variables[i]->Eval();
    }
  }

  // A parser of `text` that sees the names in `scope` (the variables before `variables_seen`);
  // the first evaluation parses it, so that a syntax error or an unknown name shows here, once,
  // with the expression named.
  std::unique_ptr<mu::Parser> make(const Spec& s, const std::string& what, const std::string& text,
                                   unsigned scope, std::size_t variables_seen) {
    auto p = std::make_unique<mu::Parser>();
    std::vector<std::string> known;
    const auto define = [&](const std::string& name, double* where) {
      define_variable(*p, name, where);
      known.push_back(name);
    };
    if (scope & kState) {
      for (std::size_t i = 0; i < d; ++i) define(s.state_names[i], x() + i);
    }
    if (scope & kAction) {
      for (std::size_t i = 0; i < m; ++i) define(s.action_names[i], u() + i);
    }
    if (scope & kNext) {
      for (std::size_t i = 0; i < d; ++i) define(next_name(s.state_names[i]), next() + i);
    }
    if (scope & kConstant) {
      for (std::size_t i = 0; i < s.constants.size(); ++i)
        define(s.constants[i].first, vars.data() + 2 * d + m + i);
    }
    if (scope & kNoise) {
      for (std::size_t i = 0; i < s.noise.size(); ++i) define(s.noise[i].name, noise() + i);
    }
    if (scope & (kVariable | kStateOnlyVariable)) {
      for (std::size_t i = 0; i < variables_seen; ++i) {
        if ((scope & kVariable) || !variable_uses_action[i])
          define(s.variables[i].first, variable(i));
      }
    }
    const auto shown = [&] {
      return what.starts_with("variables.") ? "variable " + what.substr(10) : what;
    };
    try {
      p->SetExpr(text);
      (void)p->Eval();
    } catch (const mu::Parser::exception_type& e) {
      if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN || e.GetCode() == mu::ecUNEXPECTED_VAR) {
        std::string why = "which is not known there";
        for (std::size_t i = 0; i < s.variables.size(); ++i) {
          if (s.variables[i].first != e.GetToken()) continue;
          why = i >= variables_seen
                    ? "a variable defined later (a variable sees those above it)"
                    : "a variable that uses an action or a disturbance (the goal is a set of "
                      "states)";
        }
        for (const auto& n : s.noise) {
          if (n.name == e.GetToken()) why = "a disturbance (the goal is a set of states)";
        }
        throw ExpressionError(
            what, fmt::format("expression {} = \"{}\" names '{}', {} (known: {}; and muParser's "
                              "functions and _pi, _e)",
                              shown(), text, e.GetToken(), why, fmt::join(known, ", ")));
      }
      throw ExpressionError(what, fmt::format("expression {} = \"{}\" does not parse: {}", shown(),
                                              text, e.GetMsg()));
    }
    // An expression that names nothing is the same number everywhere: NaN there ("0/0" as a
    // terminal test) would be NaN at every state.
    if (p->GetUsedVar().empty() && std::isnan(p->Eval())) {
      throw ExpressionError(
          what, fmt::format("expression {} = \"{}\" is NaN for every state", shown(), text));
    }
    // muParser takes "a = 1" (an assignment to a variable) and "a, b" (several results) as one
    // expression: neither is a value.
    if (p->GetNumResults() != 1) {
      throw ExpressionError(what, fmt::format("expression {} = \"{}\" gives {} values, not one",
                                              shown(), text, p->GetNumResults()));
    }
    if (has_assignment(text)) {
      throw ExpressionError(
          what, fmt::format("expression {} = \"{}\" assigns with '=' (compare with '==')", shown(),
                            text));
    }
    return p;
  }
};

struct ExpressionModel::PerThread {
  tbb::enumerable_thread_specific<std::unique_ptr<Evaluator>> local;
};

ExpressionModel::ExpressionModel(Spec spec)
    : spec_(std::move(spec)), per_thread_(std::make_unique<PerThread>()) {
  spec_.ode45.rel_tol = spec_.rel_tol;
  spec_.ode45.abs_tol = spec_.abs_tol;
  const Spec& s = spec_;
  const std::size_t d = s.state_names.size();
  if (d == 0 || d > kMaxIntegratorDim) {
    throw std::invalid_argument(fmt::format(
        "an expression model needs 1 to {} state components, got {}", kMaxIntegratorDim, d));
  }
  if (s.action_names.empty())
    throw std::invalid_argument("an expression model needs at least one action component");
  if (s.state_units.size() != d || s.action_units.size() != s.action_names.size() ||
      s.after_step.size() != d || s.bounds.lower.size() != d || s.bounds.upper.size() != d) {
    throw std::invalid_argument(
        "expression model: names, units, bounds and after_step disagree "
        "on the number of components");
  }
  if (s.dynamics.size() != d) {
    throw std::invalid_argument(
        fmt::format("expression model: {} {} for {} state components ({})", s.dynamics.size(),
                    s.kind == Kind::ode ? "derivatives" : "next-state expressions", d,
                    fmt::join(s.state_names, ", ")));
  }
  std::set<std::string> names;
  const auto claim = [&](const std::string& name, const char* what) {
    if (!is_identifier(name)) {
      throw std::invalid_argument(fmt::format(
          "{} name '{}' is not a name an expression can use (letters, digits, _; not a digit "
          "first)",
          what, name));
    }
    if (!names.insert(name).second) {
      throw std::invalid_argument(fmt::format("the name '{}' is used twice", name));
    }
  };
  for (const auto& n : s.state_names) claim(n, "state");
  for (const auto& n : s.action_names) claim(n, "action");
  for (const auto& n : s.state_names) claim(next_name(n), "next state");
  for (const auto& [n, text] : s.constants) claim(n, "constant");
  for (const auto& [n, text] : s.variables) claim(n, "variable");
  for (const auto& n : s.noise) {
    claim(n.name, "noise");
    validate(n);
    nominal_noise_.push_back(nominal_value(n));
  }
  for (std::size_t k = 0; k < d; ++k) {
    if (!std::isfinite(s.bounds.lower[k]) || !std::isfinite(s.bounds.upper[k]) ||
        !(s.bounds.lower[k] < s.bounds.upper[k])) {
      throw std::invalid_argument(
          fmt::format("state '{}': bounds [{}, {}] are not finite with "
                      "lower < upper",
                      s.state_names[k], s.bounds.lower[k], s.bounds.upper[k]));
    }
  }
  if (!(s.sample_time > 0.0) || !std::isfinite(s.sample_time)) {
    throw std::invalid_argument(
        fmt::format("expression model: sample_time {} must be a positive number", s.sample_time));
  }
  if (s.substeps < 1 || s.substeps > kMaxRk4Substeps) {
    throw std::invalid_argument(fmt::format("expression model: substeps = {} is outside [1, {}]",
                                            s.substeps, kMaxRk4Substeps));
  }
  if (!(s.rel_tol >= kMinRelTol) || !(s.abs_tol >= kMinAbsTol) || !std::isfinite(s.rel_tol) ||
      !std::isfinite(s.abs_tol)) {
    throw std::invalid_argument(fmt::format(
        "expression model: rel_tol = {} and abs_tol = {} must be at least {:.3g} and {:.0e} "
        "(what double precision can honour)",
        s.rel_tol, s.abs_tol, kMinRelTol, kMinAbsTol));
  }
  if (s.integrator == Integrator::ode45) validate(s.ode45);
  if (!(s.max_abs_reward > 0.0) || !std::isfinite(s.max_abs_reward)) {
    throw std::invalid_argument(fmt::format(
        "expression model: max_abs_reward {} must be a positive number", s.max_abs_reward));
  }
  if (s.reward.empty()) throw std::invalid_argument("expression model: reward is missing");

  // Constants in order, each in the ones before it.
  for (std::size_t i = 0; i < s.constants.size(); ++i) {
    mu::Parser p;
    std::vector<std::string> known;
    for (std::size_t j = 0; j < i; ++j) {
      define_variable(p, s.constants[j].first, &constant_values_[j]);
      known.push_back(s.constants[j].first);
    }
    const auto& [name, text] = s.constants[i];
    const std::string key = "constants." + name;
    double v = 0.0;
    try {
      p.SetExpr(text);
      v = p.Eval();
    } catch (const mu::Parser::exception_type& e) {
      throw ExpressionError(
          key, fmt::format("constant {} = \"{}\": {} (a constant is a number or an expression in "
                           "the constants before it: {}; an expression of the states or actions "
                           "is a variable, [model.variables])",
                           name, text, e.GetMsg(),
                           known.empty() ? "none" : fmt::format("{}", fmt::join(known, ", "))));
    }
    if (p.GetNumResults() != 1 || has_assignment(text)) {
      throw ExpressionError(
          key, fmt::format("constant {} = \"{}\" is not one value (an assignment or a list)", name,
                           text));
    }
    if (!std::isfinite(v)) {
      throw ExpressionError(
          key, fmt::format("constant {} = \"{}\" is {}, not a finite number", name, text, v));
    }
    constant_values_.push_back(v);
  }
  // Parse everything now, on this thread, so that mistakes surface here.
  per_thread_->local.local() = std::make_unique<Evaluator>(spec_, constant_values_);
}

ExpressionModel::~ExpressionModel() = default;

std::vector<std::pair<std::string, double>> ExpressionModel::parameters() const {
  std::vector<std::pair<std::string, double>> p;
  for (std::size_t i = 0; i < spec_.constants.size(); ++i)
    p.emplace_back(spec_.constants[i].first, constant_values_[i]);
  return p;
}

std::string ExpressionModel::definition() const {
  const Spec& s = spec_;
  std::vector<std::string> after, bounds;
  for (std::size_t k = 0; k < s.state_names.size(); ++k) {
    after.push_back(to_string(s.after_step[k]));
    bounds.push_back(fmt::format("[{}, {}]", s.bounds.lower[k], s.bounds.upper[k]));
  }
  std::vector<std::string> constants, variables;
  for (const auto& [name, text] : s.constants)
    constants.push_back(fmt::format("{} = {}", name, text));
  for (const auto& [name, text] : s.variables)
    variables.push_back(fmt::format("{} = {}", name, text));
  std::string out = fmt::format("kind = {}\nsample_time = {}\n", to_string(s.kind), s.sample_time);
  if (s.kind == Kind::ode) {
    out += fmt::format("integrator = {}\n", to_string(s.integrator));
    if (s.integrator == Integrator::rk4) {
      out += fmt::format("substeps = {}\n", s.substeps);
    } else if (s.integrator == Integrator::dopri5) {
      out += fmt::format("rel_tol = {}\nabs_tol = {}\n", s.rel_tol, s.abs_tol);
    } else {
      const Ode45Options& o = s.ode45;
      const auto or_default = [](const std::optional<double>& v) {
        return v ? fmt::format("{}", *v) : std::string("default");
      };
      out += fmt::format(
          "rel_tol = {}\nabs_tol = {}\nmax_step = {}\ninitial_step = {}\nnorm_control = {}\n"
          "outputs = {}\n",
          o.rel_tol, o.abs_tol, or_default(o.max_step), or_default(o.initial_step), o.norm_control,
          o.outputs);
    }
  }
  out += fmt::format("states = [{}]\nactions = [{}]\nbounds = [{}]\nafter_step = [{}]\n",
                     fmt::join(s.state_names, ", "), fmt::join(s.action_names, ", "),
                     fmt::join(bounds, ", "), fmt::join(after, ", "));
  // Written only when there are variables, so that the definition of a model without them (and
  // the solutions recorded against it) stays what it was.
  if (!variables.empty()) out += fmt::format("variables = [{}]\n", fmt::join(variables, "; "));
  // Likewise the disturbances.
  if (!s.noise.empty()) {
    std::vector<std::string> noise;
    for (const Noise& n : s.noise) noise.push_back(describe(n));
    out += fmt::format("noise = [{}]\n", fmt::join(noise, "; "));
  }
  out += fmt::format(
      "constants = [{}]\ndynamics = [{}]\nreward = {}\nterminal = {}\ngoal = {}\n"
      "max_abs_reward = {}\n",
      fmt::join(constants, "; "), fmt::join(s.dynamics, "; "), s.reward, s.terminal, s.goal,
      s.max_abs_reward);
  return out;
}

StepOutcome ExpressionModel::step(std::span<const double> x, std::span<const double> u,
                                  std::span<double> next) const {
  return step_disturbed(x, u, nominal_noise_, next);
}

StepOutcome ExpressionModel::step_disturbed(std::span<const double> x, std::span<const double> u,
                                            std::span<const double> w,
                                            std::span<double> next) const {
  auto& slot = per_thread_->local.local();
  if (!slot) slot = std::make_unique<Evaluator>(spec_, constant_values_);
  Evaluator& e = *slot;
  const Spec& s = spec_;
  const std::size_t d = e.d;
  if (w.size() != s.noise.size()) {
    throw std::invalid_argument(fmt::format("model '{}' has {} disturbances, given {} values",
                                            s.name, s.noise.size(), w.size()));
  }
  assert(x.size() == d && u.size() == e.m && next.size() == d);
  std::copy(u.begin(), u.end(), e.u());
  std::copy(w.begin(), w.end(), e.noise());
  if (s.kind == Kind::map) {
    std::copy(x.begin(), x.end(), e.x());
    e.update_variables(true);
    for (std::size_t i = 0; i < d; ++i) next[i] = e.dynamics[i]->Eval();
  } else {
    const auto rhs = [&](std::span<const double> y, std::span<double> dy) {
      std::copy(y.begin(), y.end(), e.x());
      e.update_variables(true);
      for (std::size_t i = 0; i < d; ++i) dy[i] = e.dynamics[i]->Eval();
    };
    if (s.integrator == Integrator::rk4) {
      std::copy(x.begin(), x.end(), next.begin());
      runge_kutta4(rhs, next, s.sample_time, s.substeps);
    } else if (s.integrator == Integrator::dopri5) {
      std::copy(x.begin(), x.end(), next.begin());
      dormand_prince(rhs, next, s.sample_time, s.rel_tol, s.abs_tol);
    } else {
      std::copy(x.begin(), x.end(), next.begin());
      ode45([&](std::span<const double> y, std::span<double> dy,
                std::span<const std::size_t>) { rhs(y, dy); },
            next, d, s.sample_time, s.ode45);
    }
  }
  for (std::size_t k = 0; k < d; ++k) {
    const double lo = s.bounds.lower[k], hi = s.bounds.upper[k];
    if (s.after_step[k] == AfterStep::clip) next[k] = std::clamp(next[k], lo, hi);
    if (s.after_step[k] == AfterStep::clip_below) next[k] = std::max(next[k], lo);
    if (s.after_step[k] == AfterStep::clip_above) next[k] = std::min(next[k], hi);
    if (s.after_step[k] == AfterStep::wrap) next[k] = wrap_into(next[k], lo, hi);
  }
  std::copy(x.begin(), x.end(), e.x());
  e.update_variables(true);
  std::copy(next.begin(), next.end(), e.next());
  const double reward = e.reward->Eval();
  if (!e.terminal) return {reward, false};
  // A test that is NaN (0/0, sqrt of a negative) is neither true nor false: refused at the sample
  // where it happens, rather than read as "terminal" as C++ would read it.
  const double test = e.terminal->Eval();
  if (std::isnan(test)) {
    throw InputError(fmt::format("terminal = \"{}\" is NaN at the state [{}] under the action [{}]",
                                 s.terminal, fmt::join(x, ", "), fmt::join(u, ", ")));
  }
  return {reward, test != 0.0};
}

bool ExpressionModel::in_goal(std::span<const double> x) const {
  if (spec_.goal.empty()) return false;
  auto& slot = per_thread_->local.local();
  if (!slot) slot = std::make_unique<Evaluator>(spec_, constant_values_);
  std::copy(x.begin(), x.end(), slot->x());
  slot->update_variables(false);
  const double test = slot->goal->Eval();
  if (std::isnan(test)) {
    throw InputError(
        fmt::format("goal = \"{}\" is NaN at the state [{}]", spec_.goal, fmt::join(x, ", ")));
  }
  return test != 0.0;
}

}  // namespace fuzzyq
