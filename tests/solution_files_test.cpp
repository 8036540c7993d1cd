// SPDX-License-Identifier: MIT
#include <fmt/format.h>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "fuzzyq/checkpoint_files.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/npy.hpp"
#include "fuzzyq/problems/navigation.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/problems/registry.hpp"
#include "fuzzyq/solution_files.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/table_files.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "problem_identity.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "fuzzyq-solution-test" / name;
  fs::remove_all(dir);
  return dir;
}

std::string bytes(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A model of the user's own, as a control researcher writes it: a double integrator whose
// parameter (the mass) identifies it.
class PointMass final : public fuzzyq::Model {
 public:
  explicit PointMass(double mass) : mass_(mass) {}
  std::string name() const override { return "test-point-mass"; }
  std::size_t state_dim() const override { return 2; }
  std::size_t action_dim() const override { return 1; }
  fuzzyq::Box state_bounds() const override { return {{-1, -1}, {1, 1}}; }
  double sample_time() const override { return 0.1; }
  std::vector<std::pair<std::string, double>> parameters() const override {
    return {{"mass", mass_}};
  }
  double max_abs_reward() const override { return 2.0; }
  fuzzyq::StepOutcome step(std::span<const double> x, std::span<const double> u,
                           std::span<double> next) const override {
    next[0] = std::clamp(x[0] + 0.1 * x[1], -1.0, 1.0);
    next[1] = std::clamp(x[1] + 0.1 * u[0] / mass_, -1.0, 1.0);
    return {-(x[0] * x[0] + x[1] * x[1]), false};
  }

 private:
  double mass_;
};

fuzzyq::Problem point_mass(double mass) {
  return {"my-point-mass", std::make_shared<PointMass>(mass),
          fuzzyq::ProductPartition({fuzzyq::TriangularPartition::uniform(-1, 1, 7),
                                    fuzzyq::TriangularPartition::uniform(-1, 1, 7)}),
          fuzzyq::ActionGrid({{-1.0, 0.0, 1.0}})};
}

}  // namespace

TEST_CASE("a saved solution round-trips: theta bitwise, results and options equal",
          "[io][solution]") {
  const auto p = fuzzyq::with_uniform_grid(fuzzyq::navigation_varying_problem(), {7, 7, 3, 3});
  const auto model = fuzzyq::compile_model(p);
  fuzzyq::SolverOptions o{0.95, 0.05, 1000, 2};
  o.plan = fuzzyq::PlanMode::measure;
  std::vector<fuzzyq::SolveResult> results = {fuzzyq::solve(model, fuzzyq::Variant::parallel, o)};
  REQUIRE(results[0].plan.decided_by == "measure");
  o.serial_order = fuzzyq::SerialOrder::matlab;
  results.push_back(fuzzyq::solve(model, fuzzyq::Variant::serial, o));
  const auto dir = fresh_dir("roundtrip");
  fuzzyq::save_solution(dir, p, results, "", R"({"note": "test"})");
  for (const auto& r : results) {
    const auto s = fuzzyq::load_solution(dir, p, to_string(r.variant));
    const fuzzyq::SolveResult& l = s.result();
    CHECK(l.variant == r.variant);
    CHECK(l.theta == r.theta);
    CHECK(l.iterations == r.iterations);
    CHECK(l.deltas == r.deltas);
    CHECK(l.stop_reason == r.stop_reason);
    CHECK(l.options.gamma == 0.95);
    CHECK(l.options.delta == 0.05);
    CHECK(l.options.serial_order == r.options.serial_order);
    CHECK(l.options.sweep_order == r.options.sweep_order);
    CHECK(l.options.plan == r.options.plan);
    CHECK(l.plan.body == r.plan.body);
    CHECK(l.plan.layout == r.plan.layout);
    CHECK(l.plan.decided_by == r.plan.decided_by);
    CHECK(l.plan.why == r.plan.why);
    REQUIRE(l.plan.measured.size() == r.plan.measured.size());
    for (std::size_t k = 0; k < l.plan.measured.size(); ++k) {
      CHECK(l.plan.measured[k].body == r.plan.measured[k].body);
      CHECK(l.plan.measured[k].seconds == r.plan.measured[k].seconds);
    }
    CHECK(l.error_bound() == r.error_bound());
    CHECK(s.results.size() == 2);
    CHECK(s.problem_file.empty());
  }
  CHECK_THAT(bytes(dir / "results.json"), Contains("\"note\": \"test\""));
  CHECK_THAT(bytes(dir / "results.json"), Contains("\"bump2_gx\": 4.7"));
  // Saved twice, the files are byte for byte the same (nothing depends on the run but the data).
  const auto again = fresh_dir("roundtrip-again");
  fuzzyq::save_solution(again, p, results, "", R"({"note": "test"})");
  CHECK(bytes(dir / "results.json") == bytes(again / "results.json"));
  CHECK(bytes(dir / "theta-serial.npy") == bytes(again / "theta-serial.npy"));
}

TEST_CASE("a user's own C++ model saves, loads, and is refused once its parameters change",
          "[io][solution]") {
  const fuzzyq::Problem p = point_mass(1.0);
  const auto r = fuzzyq::solve(fuzzyq::compile_model(p), fuzzyq::Variant::parallel, {0.9});
  const auto dir = fresh_dir("custom");
  fuzzyq::save_solution(dir, p, {r});
  CHECK(fuzzyq::load_solution(dir, point_mass(1.0)).result().theta == r.theta);
  CHECK_THROWS_WITH(fuzzyq::load_solution(dir, point_mass(2.0)),
                    Contains("model parameter 'mass' is 1.0 there but 2.0"));
  // Another partition is another problem, whatever the problem is called.
  fuzzyq::Problem finer = fuzzyq::with_uniform_grid(point_mass(1.0), {9, 7});
  CHECK_THROWS_WITH(fuzzyq::load_solution(dir, finer), Contains("'centers'"));
  // Its model cannot be written as a problem file: the library says so rather than guessing.
  CHECK_THROWS_WITH(fuzzyq::to_problem_file({p, {}, "", {}}),
                    Contains("neither a built-in problem nor a model of expressions"));
}

TEST_CASE("damaged or mismatched solutions are refused with a message", "[io][solution]") {
  const auto p = fuzzyq::navigation_uniform_problem();
  const auto model = fuzzyq::compile_model(p);
  const auto r = fuzzyq::solve(model, fuzzyq::Variant::serial, {});
  const auto dir = fresh_dir("damaged");
  fuzzyq::save_solution(dir, p, {r});
  const auto rewrite = [&](const std::string& from, const std::string& to) {
    std::string text = bytes(dir / "results.json");
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    std::ofstream(dir / "results.json") << text;
  };
  using fuzzyq::load_solution;
  CHECK_THROWS_WITH(load_solution(dir, p, "parallel"), Contains("holds no 'parallel' variant"));
  rewrite("\"format_version\": 3", "\"format_version\": 1");
  CHECK_THROWS_WITH(load_solution(dir, p), Contains("format_version 1 is not supported"));
  rewrite("\"format_version\": 1", "\"formut_version\": 3");
  // Found by fuzz_solution: a missing format_version escaped as nlohmann's out_of_range.
  CHECK_THROWS_AS(load_solution(dir, p), fuzzyq::InputError);
  CHECK_THROWS_WITH(load_solution(dir, p), Contains("format_version is missing"));
  rewrite("\"formut_version\": 3", "\"format_version\": 3");
  CHECK_NOTHROW(load_solution(dir, p));
  // No recorded value is believed: an edit of any field is refused by the checksum.
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"\"goal_reward\": 10.0", "\"goal_reward\": 11.0"},
           {"\"gamma\": 0.98", "\"gamma\": 0.5"},
           {"\"theta_file\": \"theta-serial.npy\"", "\"theta_file\": \"../theta-serial.npy\""},
           {"\"content_fnv1a\": \"", "\"content_fnv1a\": \"0"}}) {
    INFO(from);
    rewrite(from, to);
    CHECK_THROWS_WITH(load_solution(dir, p), Contains("does not match its checksum"));
    CHECK_THROWS_AS(load_solution(dir, p), fuzzyq::InputError);
    rewrite(to, from);
    CHECK_NOTHROW(load_solution(dir, p));
  }
  // Which library wrote a solution is not required: one without library_version, its checksum
  // made again, loads.
  {
    nlohmann::json doc = nlohmann::json::parse(bytes(dir / "results.json"));
    doc.erase("library_version");
    doc["content_fnv1a"] = fuzzyq::detail::content_hash(doc, "content_fnv1a");
    const std::string kept_results = bytes(dir / "results.json");
    std::ofstream(dir / "results.json") << doc.dump(2);
    const auto s = load_solution(dir, p);
    CHECK(s.library_version.empty());
    CHECK(s.result().theta == r.theta);
    std::ofstream(dir / "results.json") << kept_results;
  }
  // Another problem is refused by what identifies it, naming the field.
  const auto heavier = fuzzyq::make_problem("navigation-uniform", {{"goal_reward", 11.0}});
  CHECK_THROWS_WITH(load_solution(dir, heavier), Contains("model parameter 'goal_reward'"));
  CHECK_THROWS_WITH(load_solution(dir, fuzzyq::navigation_varying_problem()),
                    Contains("model name"));
  // A theta file replaced by another of the right shape.
  const std::string kept = bytes(dir / "theta-serial.npy");
  fuzzyq::write_npy(dir / "theta-serial.npy", std::vector<double>(r.theta.size(), 1.0), r.states,
                    r.actions);
  CHECK_THROWS_WITH(load_solution(dir, p), Contains("does not match its checksum theta_fnv1a"));
  std::ofstream(dir / "theta-serial.npy", std::ios::binary) << kept;
  CHECK_NOTHROW(load_solution(dir, p));
  fs::resize_file(dir / "theta-serial.npy", 1000);
  CHECK_THROWS_WITH(load_solution(dir, p), Contains("bytes of data"));
  std::ofstream(dir / "results.json") << "{ not json";
  CHECK_THROWS_WITH(load_solution(dir, p), Contains("not valid JSON"));
  CHECK_THROWS_WITH(load_solution(fresh_dir("nothing"), p), Contains("cannot open"));
}

TEST_CASE("a table's grid arrays are derived from the problem and compared, never believed",
          "[io][table][validation]") {
  // A periodic dimension, so that the wrap strides and seam bits are there to break too.
  const auto def = fuzzyq::parse_problem_file(R"toml(
[model]
name = "pendulum-swingup"
[[state]]
name = "angle"
periodic = true
linspace = 8
[[state]]
linspace = 5
)toml",
                                              "periodic.toml");
  const auto& p = def.problem;
  fuzzyq::CompileOptions co;
  co.layout = fuzzyq::Layout::stencil;
  const auto model = fuzzyq::compile_model(p, co);
  const auto dir = fresh_dir("table-grid");
  fuzzyq::write_table(dir, p, model);
  CHECK_NOTHROW(fuzzyq::read_table(dir, p));
  const auto& good = std::get<fuzzyq::StencilTable>(model.table());
  // A table whose arrays disagree with the grid, written with valid checksums (as another writer
  // might): the derived checks refuse it.
  const auto written = [&](std::vector<std::int64_t> strides, std::vector<std::int32_t> base,
                           std::vector<std::int64_t> wrap_strides, const std::string& what) {
    INFO(what);
    const fuzzyq::StencilTable bad(p.partition.size(), p.actions.size(), std::move(strides),
                                   std::move(base), good.frac(), good.reward(), good.terminal(),
                                   std::move(wrap_strides), good.wrap());
    const auto bad_dir = fresh_dir("table-grid-bad");
    fuzzyq::write_table(bad_dir, p, fuzzyq::CompiledModel(bad, fuzzyq::grid_shape(p)));
    CHECK_THROWS_WITH(fuzzyq::read_table(bad_dir, p), Contains(what));
    CHECK_THROWS_AS(fuzzyq::read_table(bad_dir, p), fuzzyq::InputError);
  };
  written({0, 0}, good.base(), good.wrap_strides(), "strides[0] is 0; the problem's grid has 5");
  written(good.strides(), good.base(), {-35, 0}, "wrap_strides[1] is 0; the problem's grid has -4");
  // A row off the seam whose lower corner moves to center 4 of 5 in the clamped dimension: every
  // corner is still a state, but the cell does not exist.
  auto base = good.base();
  std::size_t r = 0;
  while (r < good.wrap().size() && good.wrap()[r] != 0) ++r;
  REQUIRE(r < base.size());
  base[r] = 4;
  written(good.strides(), base, good.wrap_strides(),
          fmt::format("row {}: base state 4 has center 4 of 5 in dimension 1", r));
  // An array file edited in place is refused by its checksum.
  fuzzyq::write_npy_vector<std::int64_t>(
      dir / "strides.npy", std::span<const std::int64_t>(std::vector<std::int64_t>{0, 0}));
  CHECK_THROWS_WITH(fuzzyq::read_table(dir, p),
                    Contains("array 'strides' does not match its checksum"));
}

TEST_CASE("a saved compiled table solves to the same bits", "[io][table]") {
  const auto p = fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {9, 9, 5, 5});
  for (auto layout : {fuzzyq::Layout::csr, fuzzyq::Layout::csr_float, fuzzyq::Layout::stencil}) {
    fuzzyq::CompileOptions co;
    co.layout = layout;
    const auto model = fuzzyq::compile_model(p, co);
    const auto dir = fresh_dir(std::string("table-") + std::string(to_string(layout)));
    fuzzyq::write_table(dir, p, model);
    const auto loaded = fuzzyq::read_table(dir, p);
    CHECK(loaded.layout() == layout);
    CHECK(loaded.bytes() == model.bytes());
    const fuzzyq::SolverOptions o{0.9, 0.01, 1000, 2};
    CHECK(fuzzyq::solve(loaded, fuzzyq::Variant::parallel, o).theta ==
          fuzzyq::solve(model, fuzzyq::Variant::parallel, o).theta);
    const auto other =
        fuzzyq::with_uniform_grid(fuzzyq::navigation_uniform_problem(), {9, 9, 5, 6});
    CHECK_THROWS_WITH(fuzzyq::read_table(dir, other), Contains("'centers'"));
  }
}

TEST_CASE(
    "a checkpoint keeps every variant's start: after sweeps, a warm theta_0 before its "
    "first sweep, and theta_0 = 0",
    "[io][checkpoint]") {
  const fuzzyq::ProblemDefinition d = fuzzyq::builtin_definition("navigation-uniform");
  const std::size_t rows = d.problem.partition.size() * d.problem.actions.size();
  std::vector<double> swept(rows), warm(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    swept[r] = 0.25 * static_cast<double>(r % 97);
    warm[r] = -1.0 / static_cast<double>(r + 1);
  }
  const std::vector<fuzzyq::CheckpointEntry> entries = {
      {fuzzyq::Variant::parallel, 1, {swept, 3, {4.0, 2.0, 1.0}}},
      {fuzzyq::Variant::serial, 1, {warm, 0, {}}},  // not begun, from a warm start
      {fuzzyq::Variant::parallel_self, 1, {{}, 0, {}}}};
  const fs::path dir = fresh_dir("checkpoint-starts");
  fuzzyq::write_checkpoint(dir, d.problem, d.options, entries);
  const auto back = fuzzyq::read_checkpoint(dir, d.problem, d.options);
  REQUIRE(back.size() == 3);
  for (const auto& want : entries) {
    const auto got = std::find_if(back.begin(), back.end(),
                                  [&](const auto& e) { return e.variant == want.variant; });
    REQUIRE(got != back.end());
    CHECK(got->start.iterations == want.start.iterations);
    CHECK(got->start.deltas == want.start.deltas);
    CHECK(got->start.theta == want.start.theta);  // the warm one too, bitwise
  }
  // The warm theta_0 is checked as any theta: edited, it is refused by its checksum.
  auto edited = fuzzyq::read_npy(dir / "theta-serial.npy");
  edited.data[5] += 1.0;
  fuzzyq::write_npy(dir / "theta-serial.npy", edited.data, edited.rows, edited.cols);
  CHECK_THROWS_WITH(fuzzyq::read_checkpoint(dir, d.problem, d.options), Contains("checksum"));
}
