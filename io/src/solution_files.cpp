// SPDX-License-Identifier: MIT
#include "fuzzyq/solution_files.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/npy.hpp"
#include "fuzzyq/version.hpp"
#include "problem_identity.hpp"

namespace fuzzyq {

namespace {

nlohmann::json options_json(const SolverOptions& o) {
  return {{"gamma", o.gamma},
          {"delta", o.delta},
          {"max_iter", o.max_iter},
          {"threads", o.threads},
          {"serial_order", std::string(to_string(o.serial_order))},
          {"sweep_order", std::string(to_string(o.sweep_order))},
          {"plan", std::string(to_string(o.plan))},
          {"bound", o.bound},
          {"certificate", std::string(to_string(o.certificate))}};
}

nlohmann::json plan_json(const SweepPlan& p) {
  nlohmann::json measured = nlohmann::json::array();
  for (const PlanTiming& t : p.measured)
    measured.push_back({{"body", t.body}, {"seconds", t.seconds}});
  return {{"cpu_target", p.cpu_target}, {"body", p.body}, {"layout", p.layout},
          {"decided_by", p.decided_by}, {"why", p.why},   {"measured", measured}};
}

SweepPlan plan_from_json(const nlohmann::json& v) {
  SweepPlan p;
  p.cpu_target = v.value("cpu_target", std::string());  // absent before the kernels dispatched
  p.body = v.at("body").get<std::string>();
  p.layout = v.at("layout").get<std::string>();
  p.decided_by = v.at("decided_by").get<std::string>();
  p.why = v.at("why").get<std::string>();
  for (const auto& t : v.at("measured"))
    p.measured.push_back(
        {t.at("body").get<std::string>(), t.at("seconds").get<std::vector<double>>()});
  return p;
}

nlohmann::json result_json(const SolveResult& r) {
  return {
      {"options", options_json(r.options)},
      {"iterations", r.iterations},
      {"final_delta", r.final_delta()},
      {"converged", r.converged()},
      {"stop_reason", std::string(to_string(r.stop_reason))},
      {"bound", r.error_bound()},
      {"deltas", r.deltas},
      {"seconds", {{"solve", r.seconds}}},
      {"threads", r.threads},
      {"blocks", r.blocks},
      {"plan", plan_json(r.plan)},
      {"span",
       {{"change_low", r.span.change_low},
        {"change_high", r.span.change_high},
        {"shift", r.span.shift},
        {"terminal_rows", r.terminal_rows}}},
  };
}

StopReason parse_stop_reason(const std::string& text) {
  for (StopReason r :
       {StopReason::converged, StopReason::max_iterations, StopReason::stopped_by_observer}) {
    if (to_string(r) == text) return r;
  }
  throw InputError(fmt::format("unknown stop_reason '{}'", text));
}

SolveResult result_from_json(const nlohmann::json& v, Variant variant, const Problem& problem) {
  SolveResult r;
  r.variant = variant;
  const nlohmann::json& o = v.at("options");
  r.options.gamma = o.at("gamma").get<double>();
  r.options.delta = o.at("delta").get<double>();
  r.options.max_iter = o.at("max_iter").get<int>();
  r.options.threads = o.at("threads").get<int>();
  r.options.serial_order = parse_serial_order(o.at("serial_order").get<std::string>());
  r.options.bound = o.at("bound").get<double>();
  // Solutions written before the cell order existed were swept in row order.
  r.options.sweep_order = parse_sweep_order(o.value("sweep_order", std::string("rows")));
  r.options.plan = parse_plan_mode(o.value("plan", std::string("auto")));
  r.options.certificate = parse_certificate(o.value("certificate", std::string("contraction")));
  validate(r.options);
  if (const auto span = v.find("span"); span != v.end()) {
    r.span.change_low = span->at("change_low").get<double>();
    r.span.change_high = span->at("change_high").get<double>();
    r.span.shift = span->at("shift").get<double>();
    r.terminal_rows = span->at("terminal_rows").get<bool>();
  }
  r.iterations = v.at("iterations").get<int>();
  r.deltas = v.at("deltas").get<std::vector<double>>();
  if (r.deltas.size() != static_cast<std::size_t>(r.iterations)) {
    throw InputError(fmt::format("{} deltas for {} iterations", r.deltas.size(), r.iterations));
  }
  r.stop_reason = parse_stop_reason(v.at("stop_reason").get<std::string>());
  r.seconds = v.at("seconds").at("solve").get<double>();
  r.threads = v.at("threads").get<int>();
  r.blocks = v.value("blocks", 0);  // absent in solutions older than the field
  if (v.contains("plan")) r.plan = plan_from_json(v.at("plan"));  // likewise
  r.states = problem.partition.size();
  r.actions = problem.actions.size();
  return r;
}

}  // namespace

void save_solution(const std::filesystem::path& dir, const Problem& problem,
                   const std::vector<SolveResult>& results, const std::string& problem_file,
                   std::string_view extra_json,
                   const std::function<void(const std::filesystem::path&)>& also) {
  if (results.empty()) throw std::invalid_argument("save_solution: no results to save");
  replace_directory(
      dir,
      [](const std::filesystem::path& d) { return std::filesystem::exists(d / "results.json"); },
      [&](const std::filesystem::path& tmp) {
        write_solution_files(tmp, problem, results, problem_file, extra_json);
        if (also) also(tmp);
      });
}

void write_solution_files(const std::filesystem::path& dir, const Problem& problem,
                          const std::vector<SolveResult>& results, const std::string& problem_file,
                          std::string_view extra_json, const ThetaWriter& write_theta) {
  if (results.empty()) throw std::invalid_argument("save_solution: no results to save");
  nlohmann::json doc = detail::problem_identity(problem);
  doc["format"] = kSolutionFormat;
  doc["format_version"] = kSolutionFormatVersion;
  doc["library_version"] = version();
  // The first result's settings, for readers that want one gamma; each variant has its own.
  doc["gamma"] = results.front().options.gamma;
  doc["delta"] = results.front().options.delta;
  doc["max_iter"] = results.front().options.max_iter;
  doc["problem_file"] =
      problem_file.empty() ? nlohmann::json(nullptr) : nlohmann::json(problem_file);
  doc["variants"] = nlohmann::json::object();
  detail::merge_json(doc, extra_json);
  std::filesystem::create_directories(dir);
  for (const SolveResult& r : results) {
    const std::string name(to_string(r.variant));
    if (!write_theta && r.theta.size() != problem.partition.size() * problem.actions.size()) {
      throw std::invalid_argument(
          fmt::format("save_solution: the {} theta has {} entries, the problem needs {} x {}", name,
                      r.theta.size(), problem.partition.size(), problem.actions.size()));
    }
    const auto npy = dir / fmt::format("theta-{}.npy", name);
    std::string hash;
    if (write_theta) {
      hash = write_theta(npy, r);
    } else {
      write_npy(npy, r.theta, r.states, r.actions);
      hash = detail::theta_hash(r.theta);
    }
    doc["variants"][name] = result_json(r);
    doc["variants"][name]["theta_file"] = npy.filename().string();
    doc["variants"][name]["theta_fnv1a"] = hash;
  }
  // Last: the checksum of everything above, so that no recorded value is believed unchecked.
  doc["content_fnv1a"] = detail::content_hash(doc, "content_fnv1a");
  detail::write_json_file((dir / "results.json").string(), doc);
}

namespace {

nlohmann::json read_results(const std::string& file) {
  nlohmann::json doc = detail::read_json_file(file);
  if (!doc.is_object() || !doc.contains("format") || doc.at("format") != kSolutionFormat) {
    throw InputError(
        fmt::format("'{}': format is {}, not '{}'", file,
                    doc.is_object() && doc.contains("format") ? doc.at("format").dump() : "missing",
                    kSolutionFormat));
  }
  // Checked before it is read: fuzz_solution found a results.json without it escaping as
  // nlohmann's out_of_range.
  if (!doc.contains("format_version")) {
    throw InputError(fmt::format("'{}': format_version is missing", file));
  }
  const nlohmann::json& v = doc.at("format_version");
  if (!v.is_number_integer() || v.get<int>() != kSolutionFormatVersion) {
    throw InputError(fmt::format(
        "'{}': format_version {} is not supported (this fuzzyq reads version {}; a solution of "
        "version 2, written before solutions carried a checksum, is solved again)",
        file, v.dump(), kSolutionFormatVersion));
  }
  // Every recorded value (gamma, the options, the deltas, the problem file) is checked against
  // the checksum before any is used.
  const auto recorded = doc.find("content_fnv1a");
  if (recorded == doc.end() || !recorded->is_string() ||
      *recorded != detail::content_hash(doc, "content_fnv1a")) {
    throw InputError(fmt::format(
        "'{}': its content does not match its checksum content_fnv1a{}: the file was edited or "
        "damaged, and none of its values is believed (solve again)",
        file, recorded == doc.end() ? " (missing)" : ""));
  }
  return doc;
}

}  // namespace

std::string recorded_problem_file(const std::filesystem::path& dir) {
  const std::string file = (dir / "results.json").string();
  const nlohmann::json doc = read_results(file);
  try {
    const nlohmann::json& p = doc.at("problem_file");
    return p.is_null() ? std::string() : p.get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("'{}': problem_file: {}", file, e.what()));
  }
}

std::string recorded_solve_plan(const std::filesystem::path& dir) {
  const nlohmann::json doc = read_results((dir / "results.json").string());
  const auto plan = doc.find("solve_plan");
  return plan == doc.end() || plan->is_null() ? std::string() : plan->dump();
}

Solution load_solution(const std::filesystem::path& dir, const Problem& problem,
                       std::string_view variant) {
  const std::string file = (dir / "results.json").string();
  const nlohmann::json doc = read_results(file);
  const auto bad = [&](const std::string& what) {
    return InputError(fmt::format("solution '{}': {}", file, what));
  };
  detail::check_identity(doc, problem, file);
  try {
    Solution s;
    s.dir = dir;
    // Which library wrote it is told, not required: a valid solution may come from elsewhere.
    s.library_version = doc.value("library_version", std::string());
    const nlohmann::json& p = doc.at("problem_file");
    s.problem_file = p.is_null() ? std::string() : p.get<std::string>();
    const nlohmann::json& variants = doc.at("variants");
    // Unless asked: the paper's serial variant, else its parallel one, else the first saved.
    std::string chosen(variant);
    if (chosen.empty()) {
      chosen = variants.contains("serial")     ? "serial"
               : variants.contains("parallel") ? "parallel"
               : variants.empty()              ? "serial"
                                               : variants.begin().key();
    }
    if (!variants.contains(chosen)) throw bad(fmt::format("it holds no '{}' variant", chosen));
    for (const auto& [name, v] : variants.items()) {
      const Variant which = parse_variant(name);
      SolveResult r = result_from_json(v, which, problem);
      if (name == chosen) {
        // Only a plain file name beside results.json: never a path that leaves the solution.
        const std::string theta_file = v.at("theta_file").get<std::string>();
        if (theta_file.empty() || theta_file.find('/') != std::string::npos || theta_file == "." ||
            theta_file == "..") {
          throw bad(
              fmt::format("theta_file '{}' is not a file name inside the solution", theta_file));
        }
        NpyMatrix m = read_npy(dir / theta_file);
        if (m.rows != r.states || m.cols != r.actions) {
          throw bad(fmt::format("'{}' has shape ({}, {}) but the problem needs ({}, {})",
                                (dir / theta_file).string(), m.rows, m.cols, r.states, r.actions));
        }
        require_finite(m, dir / theta_file);
        if (detail::theta_hash(m.data) != v.at("theta_fnv1a").get<std::string>()) {
          throw bad(
              fmt::format("'{}' does not match its checksum theta_fnv1a: it was edited, "
                          "damaged or swapped with another variant's",
                          (dir / theta_file).string()));
        }
        r.theta = std::move(m.data);
        s.chosen = s.results.size();
      }
      s.results.push_back(std::move(r));
    }
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw bad(fmt::format("a field is missing or of the wrong type ({})", e.what()));
  } catch (const std::invalid_argument& e) {
    if (std::string_view(e.what()).starts_with("solution '")) throw;
    throw bad(e.what());
  } catch (const IoError& e) {
    throw IoError(e.what());
  } catch (const std::runtime_error& e) {
    throw bad(e.what());
  }
}

}  // namespace fuzzyq
