// SPDX-License-Identifier: MIT
// job_starts (fuzzyq/job_starts.hpp): each variant's theta_0, and what it cost.
#include "fuzzyq/job_starts.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/logger.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/log.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/solution_files.hpp"
#include "fuzzyq/solve_option_table.hpp"
#include "fuzzyq/warm_start.hpp"

namespace fuzzyq {

std::string to_json_text(const WarmStartRecord& w) {
  nlohmann::json j;
  if (!w.solution.empty()) {
    j = {{"solution", w.solution.string()}, {"variant", w.variant}};
  } else {
    j = {{"grid", fmt::format("{}", fmt::join(w.grid, ","))},
         {"variant", w.variant},
         {"certificate", w.certificate},
         {"rows", w.rows},
         {"iterations", w.iterations},
         {"solve_seconds", w.solve_seconds}};
  }
  j["seconds"] = w.seconds;
  return j.dump();
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point began) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
}

// A start from another partition of the same model: its problem and theta, and what it cost so
// far (each variant adds its own interpolation).
struct Source {
  Problem from;
  std::vector<double> theta;
  WarmStartRecord record;
};

// The saved solution in `dir`: of the same model with the same parameters, on any grid.
Source solution_source(const Problem& problem, const std::filesystem::path& dir, FrontEnd front) {
  const std::string where = option_text(front, "warm_start", dir.string());
  const auto began = std::chrono::steady_clock::now();
  const ProblemDefinition saved = [&] {
    try {
      const std::string text = recorded_problem_file(dir);
      if (text.empty()) {
        throw InputError(
            "the solution records no problem file (its model is a C++ class of your own, or "
            "Python's): start from its theta instead (fuzzyq::interpolate_theta)");
      }
      return parse_problem_file(text, (dir / "results.json").string() + " (its problem_file)");
    } catch (const std::exception&) {
      rethrow_in(where);
    }
  }();
  const Model& a = *saved.problem.model;
  const Model& b = *problem.model;
  if (a.name() != b.name() || a.parameters() != b.parameters() ||
      a.definition() != b.definition()) {
    throw InputError(fmt::format(
        "{} is a solution of model '{}', not of this problem's '{}' with its parameters", where,
        a.name(), b.name()));
  }
  try {
    Solution s = load_solution(dir, saved.problem);
    Source src{saved.problem, std::move(s.results[s.chosen].theta), {}};
    src.record.solution = dir;
    src.record.variant = std::string(to_string(s.result().variant));
    src.record.seconds = seconds_since(began);
    return src;
  } catch (const std::exception&) {
    rethrow_in(where);
  }
}

// The plan's coarser grid, solved by `variant` (or plan.warm_variant) with the plan's options.
Source coarse_source(const Problem& problem, const SolvePlan& plan, const CompileOptions& compile,
                     const StopRequest& stop, FrontEnd front, Variant variant, int coarse_blocks) {
  const std::string grid = fmt::format("{}", fmt::join(plan.warm_grid, ","));
  SolverOptions options = plan.options;
  if (is_block(plan.warm_variant.value_or(variant))) options.threads = coarse_blocks;
  CoarseStart c = [&] {
    try {
      return solve_coarse_grid(problem, CoarseGrid{plan.warm_grid, plan.warm_variant}, variant,
                               options, compile, stop);
    } catch (const Cancelled&) {
      throw;
    } catch (const InputError&) {
      throw;
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(
          fmt::format("{}: {}", option_text(front, "warm_grid", grid), e.what()));
    }
  }();
  logger()->info("warm start: {} on the {} grid in {} iterations, {:.3f} s", to_string(c.variant),
                 grid, c.iterations, c.seconds);
  Source src{std::move(c.grid), std::move(c.theta), {}};
  src.record = {plan.warm_grid,
                {},
                std::string(to_string(c.variant)),
                std::string(to_string(c.certificate)),
                c.rows,
                c.iterations,
                c.solve_seconds,
                c.seconds};
  return src;
}

}  // namespace

void check_starts(const Problem& problem, const SolvePlan& plan, const GivenStart& given,
                  FrontEnd front) {
  std::vector<std::string> named;
  const auto name = [&](std::string_view keyword) {
    return std::string(option_name(front, keyword));
  };
  if (!plan.warm_grid.empty()) named.push_back(name("warm_grid"));
  if (!given.theta0.empty()) named.push_back(name("theta0"));
  if (!given.warm_start.empty()) named.push_back(name("warm_start"));
  if (!given.resume.empty()) named.push_back(name("resume"));
  if (named.size() > 1) {
    throw std::invalid_argument(
        fmt::format("{} and {} are both starts: give at most one", named[0], named[1]));
  }
  const std::size_t states = problem.partition.size(), actions = problem.actions.size();
  if (!given.theta0.empty() && given.theta0.size() != states * actions) {
    throw std::invalid_argument(
        fmt::format("{}: {} values for the problem's {} states x {} actions",
                    option_text(front, "theta0", "..."), given.theta0.size(), states, actions));
  }
}

JobStarts job_starts(const Problem& problem, const SolvePlan& plan, const GivenStart& given,
                     const CompileOptions& compile, const StopRequest& stop, FrontEnd front,
                     const std::vector<Variant>& variants, int coarse_blocks, std::size_t first,
                     std::size_t count) {
  check_starts(problem, plan, given, front);
  JobStarts out;
  const std::size_t actions = problem.actions.size();
  if (!given.theta0.empty()) {
    const auto begin = given.theta0.begin() + static_cast<std::ptrdiff_t>(first * actions);
    for (std::size_t k = 0; k < variants.size(); ++k) {
      out.starts.push_back(
          {std::vector<double>(begin, begin + static_cast<std::ptrdiff_t>(count * actions)),
           0,
           {}});
      out.records.emplace_back();
    }
    return out;
  }
  std::optional<Source> shared;  // a saved solution's, or plan.warm_variant's coarse solve
  if (!given.warm_start.empty()) shared = solution_source(problem, given.warm_start, front);
  for (Variant v : variants) {
    if (given.warm_start.empty() && plan.warm_grid.empty()) {
      out.starts.emplace_back();
      out.records.emplace_back();
      continue;
    }
    std::optional<Source> own;
    WarmStartRecord record;
    if (!shared && plan.warm_variant) {
      shared = coarse_source(problem, plan, compile, stop, front, v, coarse_blocks);
      record = shared->record;
    } else if (shared) {
      record = shared->record;
      // A coarse solve already paid for by the first variant costs the others nothing more.
      if (record.solution.empty() && !out.records.empty()) record.seconds = 0.0;
    } else {
      own = coarse_source(problem, plan, compile, stop, front, v, coarse_blocks);
      record = own->record;
    }
    const Source& src = own ? *own : *shared;
    const auto began = std::chrono::steady_clock::now();
    out.starts.push_back({interpolate_theta(src.from, src.theta, problem, first, count), 0, {}});
    record.seconds += seconds_since(began);
    out.records.emplace_back(std::move(record));
  }
  return out;
}

}  // namespace fuzzyq
