// SPDX-License-Identifier: MIT
#include "compile_command.hpp"

#include <chrono>
#include <filesystem>
#include <memory>
#include <spdlog/spdlog.h>
#include <type_traits>

#include "fuzzyq/npy.hpp"
#include "problem_args.hpp"
#include "results_json.hpp"

namespace fuzzyq::cli {

namespace {

struct CompileArgs {
  ProblemArgs problem;
  int threads = 0;
  std::filesystem::path out = "fuzzyq-table";
};

template <class T>
void write_array(const std::filesystem::path& dir, const char* name, const std::vector<T>& v,
                 nlohmann::json& files) {
  write_npy_vector<T>(dir / fmt::format("{}.npy", name), v);
  files[name] = fmt::format("{}.npy", name);
}

void run_compile(const CompileArgs& args) {
  const Problem problem = build_problem(args.problem);
  const CompileOptions options = compile_options(args.problem, args.threads);
  const auto start = std::chrono::steady_clock::now();
  const CompiledModel model = compile_model(problem, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::filesystem::create_directories(args.out);
  nlohmann::json doc = problem_json(problem);
  doc["grid"] = args.problem.grid.empty() ? nlohmann::json(nullptr) : nlohmann::json(args.problem.grid);
  doc["layout"] = std::string(to_string(model.layout()));
  doc["rows"] = model.rows();
  doc["states"] = model.states();
  doc["bytes"] = model.bytes();
  doc["seconds"] = seconds;
  nlohmann::json files = nlohmann::json::object();
  std::visit(
      [&](const auto& t) {
        using Table = std::decay_t<decltype(t)>;
        if constexpr (std::is_same_v<Table, StencilTable>) {
          write_array(args.out, "base", t.base(), files);
          write_array(args.out, "frac", t.frac(), files);
        } else {
          write_array(args.out, "row_ptr", t.row_ptr(), files);
          write_array(args.out, "col", t.col(), files);
          write_array(args.out, "weight", t.weight(), files);
          write_array(args.out, "terminal", t.terminal(), files);
        }
        write_array(args.out, "reward", t.reward(), files);
      },
      model.table());
  doc["files"] = files;
  write_json(args.out / "table.json", doc);
  spdlog::info("wrote {}", (args.out / "table.json").string());
}

}  // namespace

void add_compile_command(CLI::App& app) {
  auto args = std::make_shared<CompileArgs>();
  CLI::App* cmd = app.add_subcommand("compile", "Compile a problem and export its transition table");
  add_problem_options(*cmd, args->problem);
  cmd->add_option("--threads", args->threads, "oneTBB threads, 0 for all cores")->capture_default_str();
  cmd->add_option("--out", args->out, "Directory for table.json and the .npy arrays")
      ->capture_default_str();
  cmd->callback([args] { run_compile(*args); });
}

}  // namespace fuzzyq::cli
