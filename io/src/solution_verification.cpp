// SPDX-License-Identifier: MIT
#include "fuzzyq/solution_verification.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <system_error>

#include "fuzzyq/solution_files.hpp"
#include "fuzzyq/table_files.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq {

SolutionVerdict verify_solution(const std::filesystem::path& dir, const Problem& problem,
                                const VerifyOptions& options) {
  SolutionVerdict out;
  const Solution first = load_solution(
      dir, problem,
      options.variants.empty() ? std::string_view{} : std::string_view(options.variants[0]));
  std::vector<std::string> names = options.variants;
  if (names.empty()) {
    for (const SolveResult& r : first.results) names.emplace_back(to_string(r.variant));
  }
  const auto began = std::chrono::steady_clock::now();
  std::error_code ec;
  out.table_saved = std::filesystem::exists(dir / "table" / "table.json", ec);
  CompileOptions co;
  co.threads = options.threads;
  const CompiledModel model =
      out.table_saved
          ? read_table(dir / "table", problem, options.table_rows, options.threads, &out.table)
          : compile_model(problem, co);
  out.table_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  for (const std::string& name : names) {
    const Solution s =
        name == to_string(first.result().variant) ? first : load_solution(dir, problem, name);
    const SolveResult& r = s.result();
    VariantVerdict v;
    v.variant = name;
    v.gamma = r.options.gamma;
    v.theta = verify_theta(model, r.theta, r.options.gamma, r.error_bound(),
                           fmt::format("'{}': the {} theta", (dir / "results.json").string(), name),
                           options.threads);
    spdlog::info(
        "{}: one sweep changes theta by {:.3g}, so it is within {:.3g} of theta* (it "
        "records {:.3g})",
        name, v.theta.residual, v.theta.certified_bound, v.theta.claimed_bound);
    out.variants.push_back(std::move(v));
  }
  return out;
}

}  // namespace fuzzyq
