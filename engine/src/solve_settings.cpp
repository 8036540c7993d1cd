// SPDX-License-Identifier: MIT
// solver_options and plan_of (fuzzyq/solve_settings.hpp): what a front end names, made into the
// solve's options and plan.
#include "fuzzyq/solve_settings.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>
#include <string>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/solver_options.hpp"
#include "fuzzyq/warm_start.hpp"

namespace fuzzyq {

namespace {

// parse(text) for option `keyword`; its refusal names the option as the front end spells it.
template <class Parse>
auto parsed(const SolveSettings& s, std::string_view keyword, const std::string& text,
            const Parse& parse) {
  try {
    return parse(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(
        fmt::format("{}: {}", option_text(s.front, keyword, text, true), e.what()));
  }
}

}  // namespace

SolverOptions solver_options(const SolverOptions& problem_options, const SolveSettings& s) {
  SolverOptions o = problem_options;
  if (s.gamma) o.gamma = *s.gamma;
  if (s.delta) o.delta = *s.delta;
  if (s.bound) o.bound = *s.bound;
  if (s.max_iter) o.max_iter = *s.max_iter;
  if (s.max_sweep_terms) o.max_sweep_terms = *s.max_sweep_terms;
  o.threads = s.threads;
  if (s.certificate) o.certificate = parsed(s, "certificate", *s.certificate, parse_certificate);
  if (s.serial_order)
    o.serial_order = parsed(s, "serial_order", *s.serial_order, parse_serial_order);
  o.sweep_order = parsed(s, "sweep_order", s.sweep_order, parse_sweep_order);
  if (s.replay.empty()) o.plan = parsed(s, "plan", s.plan, parse_plan_mode);
  try {
    validate(o);
  } catch (const std::invalid_argument& e) {
    // validate names the option first ("gamma = 1.5 is outside [0, 1)"): on the command line the
    // flag that gave it goes in front.
    const std::string_view what = e.what();
    const std::string_view name = what.substr(0, what.find_first_of(" :"));
    for (const SolveOptionSpec& spec : kSolveOptions) {
      if (spec.keyword == name && s.front == FrontEnd::command_line && !spec.flag.empty())
        throw std::invalid_argument(fmt::format("{}: {}", spec.flag, what));
    }
    throw;
  }
  return o;
}

SolvePlan plan_of(const Problem& problem, const SolverOptions& options, const SolveSettings& s) {
  const auto name = [&](std::string_view keyword) {
    return std::string(option_name(s.front, keyword));
  };
  std::optional<Variant> warm_variant;
  if (s.warm_variant) {
    const std::string given = option_text(s.front, "warm_variant", *s.warm_variant, true);
    if (s.warm_grid.empty()) {
      throw std::invalid_argument(fmt::format("{} names the variant of {}'s coarse solve: give {}",
                                              given, name("warm_grid"), name("warm_grid")));
    }
    // One variant: a list ("both", "a,b") is refused by its count, anything else by parse_variant.
    const std::string& text = *s.warm_variant;
    if (text == "both" || text == "all" || text.find(',') != std::string::npos) {
      const std::vector<Variant> v =
          parsed(s, "warm_variant", text, [](const std::string& t) { return parse_variants(t); });
      throw std::invalid_argument(
          fmt::format("{} names {} variants: the coarse solve is one", given, v.size()));
    }
    warm_variant = parsed(s, "warm_variant", text, [](const std::string& t) {
      return parse_variant(t);
    });
  }
  if (!s.replay.empty()) {
    const auto refuse = [&](bool given, std::string_view keyword) {
      if (given) {
        throw std::invalid_argument(fmt::format(
            "{} replays a recorded route, which names its variants, certificate, serial order "
            "and warm grid: give no {} with it",
            s.replay_where, name(keyword)));
      }
    };
    refuse(!s.variants.empty(), "variant");
    refuse(s.certificate.has_value(), "certificate");
    refuse(s.serial_order.has_value(), "serial_order");
    refuse(!s.warm_grid.empty(), "warm_grid");
    refuse(s.warm_variant.has_value(), "warm_variant");
    SolvePlan plan = replay_plan(s.replay, problem, options, s.replay_where);
    if (s.start != SolveRequest::Start::none) plan.warm_grid.clear();
    return plan;
  }
  SolveRequest request;
  request.variants = s.variants;
  if (s.certificate) request.certificate = options.certificate;
  if (s.serial_order) request.serial_order = options.serial_order;
  if (!s.warm_grid.empty()) {
    try {
      check_coarse_counts(problem, s.warm_grid);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format(
          "{}: {}",
          option_text(s.front, "warm_grid", fmt::format("{}", fmt::join(s.warm_grid, ","))),
          e.what()));
    }
    request.warm_grid = s.warm_grid;
  }
  request.warm_variant = warm_variant;
  request.start = s.start;
  request.distributed = s.distributed;
  return plan_solve(problem, options, request);
}

}  // namespace fuzzyq
