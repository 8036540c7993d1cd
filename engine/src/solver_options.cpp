// SPDX-License-Identifier: MIT
#include "fuzzyq/solver_options.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fuzzyq/errors.hpp"

namespace fuzzyq {

namespace {
// The value of `table` named `text`, or std::invalid_argument naming it and the known names.
template <class E, std::size_t N>
E parse_named(const std::array<NamedValue<E>, N>& table, std::string_view what,
              std::string_view text) {
  if (const auto v = value_named(table, text)) return *v;
  throw std::invalid_argument(
      fmt::format("unknown {} '{}' (known: {})", what, text, names_in(table)));
}
}  // namespace

std::string_view to_string(SerialOrder order) noexcept { return name_in(kSerialOrders, order); }
SerialOrder parse_serial_order(std::string_view text) {
  return parse_named(kSerialOrders, "serial order", text);
}
std::string_view to_string(SweepOrder order) noexcept { return name_in(kSweepOrders, order); }
SweepOrder parse_sweep_order(std::string_view text) {
  return parse_named(kSweepOrders, "sweep order", text);
}
std::string_view to_string(PlanMode mode) noexcept { return name_in(kPlanModes, mode); }
PlanMode parse_plan_mode(std::string_view text) {
  return parse_named(kPlanModes, "plan mode", text);
}
std::string_view to_string(Certificate certificate) noexcept {
  return name_in(kCertificates, certificate);
}
Certificate parse_certificate(std::string_view text) {
  return parse_named(kCertificates, "certificate", text);
}

SpanInterval span_interval(double gamma, double low, double high, bool terminal_rows) noexcept {
  if (terminal_rows) {
    low = std::min(low, 0.0);
    high = std::max(high, 0.0);
  }
  const double f = gamma / (1.0 - gamma);
  return {f * (low + high) / 2.0, f * (high - low) / 2.0};
}

void validate(const SolverOptions& o) {
  if (!(o.gamma >= 0.0 && o.gamma < 1.0)) {  // also refuses NaN
    throw std::invalid_argument(fmt::format("gamma = {} is outside [0, 1)", o.gamma));
  }
  if (!(o.delta > 0.0) || !std::isfinite(o.delta)) {
    throw std::invalid_argument(fmt::format("delta = {} must be a positive number", o.delta));
  }
  if (o.max_iter < 1)
    throw std::invalid_argument(fmt::format("max_iter = {} must be >= 1", o.max_iter));
  if (o.threads < 0 || o.threads > kMaxThreads) {
    throw std::invalid_argument(
        fmt::format("threads = {} is outside 0 to {} (0: all cores)", o.threads, kMaxThreads));
  }
  if (!(o.bound >= 0.0) || !std::isfinite(o.bound)) {
    throw std::invalid_argument(
        fmt::format("bound = {} must be a finite number >= 0 (0: stop on delta)", o.bound));
  }
  if (o.certificate == Certificate::span && !(o.bound > 0.0)) {
    throw std::invalid_argument(
        "certificate = span certifies a bound: give bound > 0 (it has no delta to stop on)");
  }
  if (!(o.max_sweep_terms >= 0.0) || !std::isfinite(o.max_sweep_terms)) {
    throw std::invalid_argument(fmt::format(
        "max_sweep_terms = {} must be a finite number >= 0 (0: no limit)", o.max_sweep_terms));
  }
}

void check_sweep_terms(std::size_t rows, std::size_t corners, std::size_t actions,
                       const SolverOptions& options) {
  const double terms =
      static_cast<double>(rows) * static_cast<double>(corners) * static_cast<double>(actions);
  if (options.max_sweep_terms > 0.0 && terms > options.max_sweep_terms) {
    throw ResourceError(fmt::format(
        "one sweep is {:.3g} corner x action terms ({} rows x {} corners x {} actions), more than "
        "the {:.3g} a solve may take per sweep (max_sweep_terms, --max-sweep-terms; 0: no "
        "limit): at a few 10^9 terms a second that is {:.0f} s per sweep",
        terms, rows, corners, actions, options.max_sweep_terms, terms / 3e9));
  }
}

bool meets_stop_rule(const SolverOptions& options, double delta) noexcept {
  return options.bound > 0.0 ? options.gamma * delta / (1.0 - options.gamma) <= options.bound
                             : delta <= options.delta;
}

double stop_delta(const SolverOptions& options) noexcept {
  return options.bound > 0.0 && options.gamma > 0.0
             ? options.bound * (1.0 - options.gamma) / options.gamma
             : options.delta;
}

}  // namespace fuzzyq
