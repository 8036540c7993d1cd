// SPDX-License-Identifier: MIT
// plan_solve (fuzzyq/solve_plan.hpp): the route of a solve, decided once from the problem's shape,
// the goal and what the caller named.
#include "fuzzyq/solve_plan.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "fuzzyq/errors.hpp"

namespace fuzzyq {

namespace {

std::size_t rows_of(const std::vector<std::size_t>& counts, std::size_t actions) {
  std::size_t states = 1;
  for (std::size_t n : counts) states *= n;
  return states * actions;
}

std::vector<std::size_t> counts_of(const Problem& problem) {
  std::vector<std::size_t> counts;
  for (std::size_t k = 0; k < problem.partition.dims(); ++k)
    counts.push_back(problem.partition.dim(k).size());
  return counts;
}

std::string grid_text(const std::vector<std::size_t>& counts) {
  return fmt::format("{}", fmt::join(counts, ","));
}

// The plan of a solve run as named: the variants named (else the paper's two), the certificate
// named (else the contraction bound), the warm start named (else none).
SolvePlan as_named(SolvePlan plan, const SolveRequest& request, const SolverOptions& options) {
  plan.decided_by = "request";
  const bool named = !request.variants.empty();
  plan.variants =
      named ? request.variants : std::vector<Variant>{Variant::parallel, Variant::serial};
  plan.route = variants_text(plan.variants) + " as named";
  plan.choices.push_back({"variants", variants_text(plan.variants),
                          named ? "named"
                          : options.bound > 0.0
                              ? "none named; under mpirun a bound is solved by the paper's two"
                              : "none named, and the stop is on delta: the paper's two variants, "
                                "as in its experiment"});
  plan.choices.push_back({"certificate", std::string(to_string(plan.options.certificate)),
                          request.certificate ? "named" : "the default: the contraction bound"});
  return plan;
}

}  // namespace

std::size_t coarse_count(std::size_t n) {
  if (n <= 3) return n;
  if (n % 2 == 0) return n / 2;
  const std::size_t low = (n - 1) / 2;
  return low % 2 == 1 ? low : low + 1;
}

std::vector<std::size_t> coarse_grid(const Problem& problem) {
  std::vector<std::size_t> counts = counts_of(problem);
  for (std::size_t& n : counts) n = coarse_count(n);
  return counts;
}

SolvePlan plan_solve(const Problem& problem, const SolverOptions& options,
                     const SolveRequest& request) {
  SolvePlan plan;
  plan.options = options;
  if (request.certificate) plan.options.certificate = *request.certificate;
  if (request.serial_order) plan.options.serial_order = *request.serial_order;
  plan.warm_grid = request.warm_grid;
  plan.warm_variant = request.warm_variant;
  const bool goal = options.bound > 0.0 && request.variants.empty() && !request.distributed;
  if (!goal) return as_named(std::move(plan), request, options);

  plan.decided_by = "goal";
  const std::size_t rows = problem.partition.size() * problem.actions.size();
  const std::vector<std::size_t> coarse = coarse_grid(problem);
  const std::size_t coarse_rows = rows_of(coarse, problem.actions.size());
  const bool big = kWarmGridRowsRatio * coarse_rows <= rows;
  const bool may_add_warm = request.start == SolveRequest::Start::none && request.warm_grid.empty();
  // A stochastic model's rows are expectations, which the self rule cannot solve in closed form:
  // its routes take the paper's rule.
  const std::size_t nodes = noise_nodes(problem.model->noise()).count();
  const bool stochastic = nodes > 1;
  const std::string no_self =
      fmt::format("; the model's {} disturbance nodes a row rule out the self rule", nodes);

  if (request.certificate == Certificate::span) {
    // The span certificate holds for the parallel variant alone.
    plan.variants = {Variant::parallel};
    plan.route = "parallel under the span certificate";
    plan.choices.push_back(
        {"variants", "parallel", "the span certificate is named, and holds for parallel only"});
    plan.choices.push_back({"certificate", "span", "named"});
    return plan;
  }
  if (request.serial_order == SerialOrder::matlab) {
    // Block Gauss-Seidel sweeps in the c or value order; the toolbox's order is the serial one's.
    const Variant serial = stochastic ? Variant::serial : Variant::serial_self;
    plan.variants = {serial};
    plan.options.certificate = Certificate::contraction;
    plan.route = fmt::format("{} in the toolbox's order", to_string(serial));
    plan.choices.push_back(
        {"variants", std::string(to_string(serial)),
         stochastic ? "the matlab order is named, which only the serial variants sweep" + no_self
                    : "the matlab order is named, which only the serial variants sweep; the self "
                      "rule takes a fraction of the paper's sweeps to the same fixed point"});
    plan.choices.push_back({"certificate", "contraction", "the only one for a serial variant"});
    return plan;
  }

  // Gauss-Seidel with each row's own term solved exactly (block-gs-self: one block per thread)
  // carries the goal's value across the grid within a sweep; in the order of decreasing value of
  // a warm start it needs a few sweeps from a good start (docs/DESIGN.md, the value order).
  const Variant block = stochastic ? Variant::block_gs : Variant::block_gs_self;
  plan.variants = {block};
  plan.options.certificate = Certificate::contraction;
  plan.choices.push_back(
      {"variants", std::string(to_string(block)),
       stochastic
           ? "Gauss-Seidel, one block per thread: it carries the goal's value across the grid "
             "within a sweep" +
                 no_self
           : "the fastest route to a certified bound the planner knows: Gauss-Seidel with each "
             "row's own term solved exactly, one block per thread (on the paper's problem 65 "
             "sweeps against the parallel variant's 343, and 201 under the span certificate)"});
  plan.choices.push_back(
      {"certificate", "contraction",
       "the span certificate holds for the parallel variant only; the contraction bound holds for "
       "every variant"});
  const bool warm = !request.warm_grid.empty() || request.start == SolveRequest::Start::theta ||
                    (request.start == SolveRequest::Start::checkpoint && big) ||
                    (may_add_warm && big);
  if (may_add_warm && big) {
    plan.warm_grid = coarse;
    plan.warm_variant = Variant::parallel;
    plan.choices.push_back(
        {"warm_grid", grid_text(coarse),
         fmt::format("the coarser grid of about half the centers per dimension has {} rows, at "
                     "most 1/{} of the {}: its solve, by the parallel variant under the span "
                     "certificate, gives a start a few sweeps from the goal",
                     coarse_rows, kWarmGridRowsRatio, rows)});
  } else if (may_add_warm) {
    plan.choices.push_back(
        {"warm_grid", "",
         fmt::format("none: the coarser grid of about half the centers per dimension has {} "
                     "rows, more than 1/{} of the {}, and its solve would cost about as much "
                     "as it saves",
                     coarse_rows, kWarmGridRowsRatio, rows)});
  } else if (!request.warm_grid.empty()) {
    if (!plan.warm_variant) plan.warm_variant = Variant::parallel;
    plan.choices.push_back({"warm_grid", grid_text(request.warm_grid),
                            request.warm_variant
                                ? "named, with its variant"
                                : "named; solved by the parallel variant under the span "
                                  "certificate, the fastest coarse solve"});
  } else {
    plan.choices.push_back({"warm_grid", "",
                            request.start == SolveRequest::Start::theta
                                ? "none: a start is given"
                                : "none: the checkpoint holds the start"});
  }
  if (!request.serial_order) plan.options.serial_order = warm ? SerialOrder::value : SerialOrder::c;
  if (plan.options.serial_order == SerialOrder::value && !warm &&
      request.start == SolveRequest::Start::none) {
    // A value order needs a start to order by: give it the coarser grid's, in place of the
    // reason there was none.
    plan.warm_grid = coarse;
    plan.warm_variant = Variant::parallel;
    std::erase_if(plan.choices, [](const PlanChoice& c) { return c.what == "warm_grid"; });
    plan.choices.push_back(
        {"warm_grid", grid_text(coarse),
         "the value order is named, and orders the states by a start: the coarser grid's"});
  }
  plan.choices.push_back(
      {"serial_order", std::string(to_string(plan.options.serial_order)),
       request.serial_order ? "named"
       : warm ? "decreasing value of the warm start: the goal's value crosses the grid in one sweep"
              : "the row order: from theta_0 = 0 every state ties in value"});
  plan.route = plan.warm_grid.empty() ? fmt::format("{} in the {} order", to_string(block),
                                                    to_string(plan.options.serial_order))
                                      : fmt::format("{} in the value order from the {} grid",
                                                    to_string(block), grid_text(plan.warm_grid));
  return plan;
}

SolvePlan replay_plan(std::string_view json_text, const Problem& problem,
                      const SolverOptions& options, std::string_view where) {
  const auto bad = [&](const std::string& what) {
    return InputError(fmt::format("{}: solve_plan: {}", where, what));
  };
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    throw bad(fmt::format("not JSON ({})", e.what()));
  }
  SolvePlan plan;
  plan.options = options;
  plan.decided_by = "replay";
  try {
    // Each key through its own parser, whose refusal names the value.
    const auto text = [&](const char* key) { return doc.at(key).get<std::string>(); };
    const auto parsed = [&](const char* key, const auto& parse) {
      try {
        return parse(text(key));
      } catch (const std::invalid_argument& e) {
        throw bad(fmt::format("{}: {}", key, e.what()));
      }
    };
    plan.route = text("route");
    for (const auto& v : doc.at("variants")) {
      const std::string name = v.get<std::string>();
      try {
        plan.variants.push_back(parse_variant(name));
      } catch (const std::invalid_argument& e) {
        throw bad(fmt::format("variants: {}", e.what()));
      }
    }
    if (plan.variants.empty()) throw bad("variants: none");
    plan.options.certificate = parsed("certificate", parse_certificate);
    plan.options.serial_order = parsed("serial_order", parse_serial_order);
    if (!doc.at("warm_grid").is_null()) {
      const std::string grid = text("warm_grid");
      std::size_t at = 0;
      while (at <= grid.size()) {
        const std::size_t comma = std::min(grid.find(',', at), grid.size());
        const std::string item = grid.substr(at, comma - at);
        std::size_t used = 0;
        unsigned long long n = 0;
        try {
          n = std::stoull(item, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (item.empty() || used != item.size() || item[0] == '-')
          throw bad(fmt::format("warm_grid '{}': '{}' is not a count", grid, item));
        plan.warm_grid.push_back(static_cast<std::size_t>(n));
        at = comma + 1;
      }
      if (plan.warm_grid.size() != problem.partition.dims()) {
        throw bad(fmt::format("warm_grid '{}' has {} counts for the problem's {} dimensions", grid,
                              plan.warm_grid.size(), problem.partition.dims()));
      }
      for (std::size_t k = 0; k < plan.warm_grid.size(); ++k) {
        if (plan.warm_grid[k] < 2 || plan.warm_grid[k] > problem.partition.dim(k).size()) {
          throw bad(
              fmt::format("warm_grid '{}': {} centers in dimension {}, not in 2 to the "
                          "problem's {}",
                          grid, plan.warm_grid[k], k, problem.partition.dim(k).size()));
        }
      }
    }
    if (!doc.at("warm_variant").is_null())
      plan.warm_variant = parsed("warm_variant", parse_variant);
    for (const auto& c : doc.at("choices")) {
      plan.choices.push_back({c.at("what").get<std::string>(), c.at("value").get<std::string>(),
                              c.at("why").get<std::string>()});
    }
  } catch (const nlohmann::json::exception& e) {
    throw bad(e.what());
  }
  if (plan.options.certificate == Certificate::span) {
    for (Variant v : plan.variants) {
      if (v != Variant::parallel)
        throw bad(
            fmt::format("the span certificate holds for parallel only, not {}", to_string(v)));
    }
  }
  return plan;
}

std::string to_json_text(const SolvePlan& plan) {
  nlohmann::json choices = nlohmann::json::array();
  for (const PlanChoice& c : plan.choices)
    choices.push_back({{"what", c.what}, {"value", c.value}, {"why", c.why}});
  std::vector<std::string> variants;
  for (Variant v : plan.variants) variants.emplace_back(to_string(v));
  return nlohmann::json{
      {"decided_by", plan.decided_by},
      {"route", plan.route},
      {"variants", variants},
      {"certificate", std::string(to_string(plan.options.certificate))},
      {"serial_order", std::string(to_string(plan.options.serial_order))},
      {"warm_grid", plan.warm_grid.empty() ? nlohmann::json(nullptr)
                                           : nlohmann::json(grid_text(plan.warm_grid))},
      {"warm_variant", plan.warm_variant
                           ? nlohmann::json(std::string(to_string(*plan.warm_variant)))
                           : nlohmann::json(nullptr)},
      {"choices", choices}}
      .dump();
}

}  // namespace fuzzyq
