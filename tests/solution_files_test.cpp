// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "cli_parse.hpp"
#include "fuzzyq/navigation_problem.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "solution_files.hpp"
#include "table_files.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "fuzzyq-solution-test" / name;
  fs::remove_all(dir);
  return dir;
}
}  // namespace

TEST_CASE("a saved solution round-trips: theta bitwise, metadata equal", "[io][solution]") {
  const auto p = fuzzyq::with_uniform_grid(fuzzyq::navigation_varying_problem(), {7, 7, 3, 3});
  const auto model = fuzzyq::compile_model(p);
  const fuzzyq::SolverOptions o{0.95, 0.05, 1000, 2};
  const std::vector<fuzzyq::SolveResult> results = {
      fuzzyq::solve(model, fuzzyq::Variant::parallel, o),
      fuzzyq::solve(model, fuzzyq::Variant::serial, o)};
  const auto dir = fresh_dir("roundtrip");
  fuzzyq::cli::save_solution(dir, p, "7,7,3,3", o, results, {{"note", "test"}});
  for (const auto& r : results) {
    const auto s = fuzzyq::cli::load_solution(dir, std::string(to_string(r.variant)));
    CHECK(s.theta == r.theta);
    CHECK(s.gamma == 0.95);
    CHECK(s.problem.partition.size() == p.partition.size());
    const auto& v = s.doc.at("variants").at(std::string(to_string(r.variant)));
    CHECK(v.at("iterations") == r.iterations);
    CHECK(v.at("deltas").get<std::vector<double>>() == r.deltas);
    CHECK(v.at("stop_reason") == std::string(to_string(r.stop_reason)));
    CHECK(s.doc.at("note") == "test");
    CHECK(s.doc.at("format_version") == fuzzyq::cli::kSolutionFormatVersion);
    CHECK(s.doc.at("problem_parameters").at("bump2_gx") == 4.7);
  }
  // Saved twice, the files are byte for byte the same (nothing depends on the run but the data).
  const auto again = fresh_dir("roundtrip-again");
  fuzzyq::cli::save_solution(again, p, "7,7,3,3", o, results, {{"note", "test"}});
  const auto bytes = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  CHECK(bytes(dir / "results.json") == bytes(again / "results.json"));
  CHECK(bytes(dir / "theta-serial.npy") == bytes(again / "theta-serial.npy"));
}

TEST_CASE("damaged or mismatched solutions are refused with a message", "[io][solution]") {
  const auto p = fuzzyq::navigation_uniform_problem();
  const auto model = fuzzyq::compile_model(p);
  const fuzzyq::SolverOptions o;
  const auto r = fuzzyq::solve(model, fuzzyq::Variant::serial, o);
  const auto dir = fresh_dir("damaged");
  fuzzyq::cli::save_solution(dir, p, "", o, {r});
  const auto rewrite = [&](const std::string& from, const std::string& to) {
    std::ifstream in(dir / "results.json");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    std::ofstream(dir / "results.json") << text;
  };
  using fuzzyq::cli::load_solution;
  CHECK_THROWS_WITH(load_solution(dir, "parallel"), Contains("holds no 'parallel' variant"));
  rewrite("\"format_version\": 1", "\"format_version\": 2");
  CHECK_THROWS_WITH(load_solution(dir, ""), Contains("format_version 2 is not supported"));
  rewrite("\"format_version\": 2", "\"format_version\": 1");
  rewrite("\"goal_reward\": 10.0", "\"goal_reward\": 11.0");
  CHECK_THROWS_WITH(load_solution(dir, ""), Contains("'problem_parameters' differ"));
  rewrite("\"goal_reward\": 11.0", "\"goal_reward\": 10.0");
  rewrite("\"problem\": \"navigation-uniform\"", "\"problem\": \"navigation-varying\"");
  CHECK_THROWS_WITH(load_solution(dir, ""), Contains("'centers' differ"));
  rewrite("\"problem\": \"navigation-varying\"", "\"problem\": \"navigation-uniform\"");
  CHECK_NOTHROW(load_solution(dir, ""));
  fs::resize_file(dir / "theta-serial.npy", 1000);
  CHECK_THROWS_WITH(load_solution(dir, ""), Contains("bytes of data"));
  std::ofstream(dir / "results.json") << "{ not json";
  CHECK_THROWS_WITH(load_solution(dir, ""), Contains("not valid JSON"));
  CHECK_THROWS_WITH(load_solution(fresh_dir("nothing"), ""), Contains("cannot open solution"));
}

TEST_CASE("a saved compiled table solves to the same bits", "[io][table]") {
  const auto p = fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {9, 9, 5, 5});
  for (auto layout : {fuzzyq::Layout::csr, fuzzyq::Layout::csr_float, fuzzyq::Layout::stencil}) {
    fuzzyq::CompileOptions co;
    co.layout = layout;
    const auto model = fuzzyq::compile_model(p, co);
    const auto dir = fresh_dir(std::string("table-") + std::string(to_string(layout)));
    fuzzyq::cli::write_table(dir, p, "9,9,5,5", model, 0.0);
    const auto loaded = fuzzyq::cli::read_table(dir, p, "9,9,5,5");
    CHECK(loaded.layout() == layout);
    CHECK(loaded.bytes() == model.bytes());
    const fuzzyq::SolverOptions o{0.9, 0.01, 1000, 2};
    CHECK(fuzzyq::solve(loaded, fuzzyq::Variant::parallel, o).theta ==
          fuzzyq::solve(model, fuzzyq::Variant::parallel, o).theta);
    CHECK_THROWS_WITH(fuzzyq::cli::read_table(dir, p, "9,9,5,6"), Contains("'grid'"));
  }
}
