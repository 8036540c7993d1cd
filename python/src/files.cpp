// SPDX-License-Identifier: MIT
// fuzzyq.save and fuzzyq.load: solutions in the library's format (docs/FORMATS.md), so that the
// command line and Python read each other's results.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "fuzzyq/solution_files.hpp"
#include "fuzzyq/solution_verification.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace fuzzyq::python {

namespace {

// What results.json records beside the results: each variant's warm start from a coarser grid
// (warm_grid), by its own fields, and the solve plan.
nlohmann::json extra_of(const std::vector<std::shared_ptr<ResultHandle>>& rs) {
  nlohmann::json extra = nlohmann::json::object();
  for (const auto& r : rs) {
    if (!r->warm_start) continue;
    extra["warm_start"][std::string(to_string(r->result.variant))] =
        nlohmann::json::parse(to_json_text(*r->warm_start));
  }
  if (!rs.front()->solve_plan.empty())
    extra["solve_plan"] = nlohmann::json::parse(rs.front()->solve_plan);
  return extra;
}

// A directory of its own under the system's temporary one, removed with this.
struct ScratchDir {
  std::filesystem::path path;
  ScratchDir() {
    static std::atomic<unsigned> count{0};
    path = std::filesystem::temp_directory_path() /
           fmt::format("fuzzyq-pickle-{}-{}", ::getpid(), count++);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

}  // namespace

py::tuple result_state(const ResultHandle& r) {
  // The solution format is the one serialisation of a result (its checksums included): saved to
  // a scratch directory and carried as its files' bytes, with the problem pickled on its own.
  const ScratchDir scratch;
  const auto handle = std::make_shared<ResultHandle>();
  handle->result = r.result;
  handle->warm_start = r.warm_start;
  handle->solve_plan = r.solve_plan;
  const std::string extra = extra_of({handle}).dump();
  {
    const py::gil_scoped_release unlocked;
    save_solution(scratch.path, r.problem->problem, {r.result}, {}, extra);
  }
  py::dict files;
  for (const auto& entry : std::filesystem::directory_iterator(scratch.path)) {
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    files[py::str(entry.path().filename().string())] = py::bytes(bytes);
  }
  py::object warm = py::none();
  if (r.warm_start) {
    const WarmStartRecord& w = *r.warm_start;
    warm = py::make_tuple(w.grid, w.solution, w.variant, w.certificate, w.rows, w.iterations,
                          w.solve_seconds, w.seconds);
  }
  return py::make_tuple(py::cast(r.problem), files, r.compile_seconds, r.solve_plan, warm);
}

std::shared_ptr<ResultHandle> result_from_state(const py::tuple& state) {
  if (state.size() != 5) throw std::invalid_argument("a pickled Result holds five parts");
  const ScratchDir scratch;
  std::filesystem::create_directories(scratch.path);
  for (const auto& [name, bytes] : state[1].cast<py::dict>()) {
    const auto file = std::filesystem::path(name.cast<std::string>()).filename();
    std::ofstream out(scratch.path / file, std::ios::binary);
    out << bytes.cast<std::string>();
  }
  auto h = std::make_shared<ResultHandle>();
  h->problem = state[0].cast<ProblemHandle>();
  {
    const py::gil_scoped_release unlocked;
    Solution s = load_solution(scratch.path, h->problem->problem);
    h->result = std::move(s.results.at(s.chosen));
  }
  h->compile_seconds = state[2].cast<double>();
  h->solve_plan = state[3].cast<std::string>();
  if (!state[4].is_none()) {
    const auto w = state[4].cast<py::tuple>();
    WarmStartRecord r;
    r.grid = w[0].cast<std::vector<std::size_t>>();
    r.solution = w[1].cast<std::filesystem::path>();
    r.variant = w[2].cast<std::string>();
    r.certificate = w[3].cast<std::string>();
    r.rows = w[4].cast<std::size_t>();
    r.iterations = w[5].cast<int>();
    r.solve_seconds = w[6].cast<double>();
    r.seconds = w[7].cast<double>();
    h->warm_start = std::move(r);
  }
  return h;
}

void bind_files(py::module_& m) {
  m.def(
      "save",
      [](const std::filesystem::path& dir, const std::vector<std::shared_ptr<ResultHandle>>& rs) {
        if (rs.empty()) throw std::invalid_argument("save: no results given");
        const ProblemHandle& problem = rs.front()->problem;
        std::vector<SolveResult> results;
        for (const auto& r : rs) {
          if (r->problem != problem) {
            throw std::invalid_argument(
                "save: the results are of different problems; one solution holds one problem's");
          }
          results.push_back(r->result);
        }
        // The problem file that rebuilds the problem, so that fuzzyq.load and the command line
        // read the solution with no other file (a problem of neither kind has none).
        std::string problem_file;
        try {
          problem_file = to_problem_file(*problem);
        } catch (const std::invalid_argument&) {
        }
        const nlohmann::json extra = extra_of(rs);
        py::gil_scoped_release unlocked;
        save_solution(dir, problem->problem, results, problem_file, extra.dump());
      },
      "dir"_a, "results"_a,
      "Writes results (a list of Results of one problem) to the directory `dir` as one solution "
      "(results.json and theta-<variant>.npy), replacing an old solution there atomically.");
  m.def(
      "load",
      [](const std::filesystem::path& dir, const std::string& variant,
         const std::optional<ProblemHandle>& given, bool verify) {
        ProblemHandle problem;
        if (given) {
          problem = *given;
        } else {
          const std::string text = recorded_problem_file(dir);
          if (text.empty()) {
            throw std::invalid_argument(
                "'" + dir.string() +
                "' records no problem file to rebuild its problem from (a model written in "
                "Python has none): pass the problem, fuzzyq.load(dir, problem=p)");
          }
          problem = std::make_shared<ProblemDefinition>(
              parse_problem_file(text, (dir / "results.json").string()));
        }
        Solution s = load_solution(dir, problem->problem, variant);
        if (verify) {
          // Checked, not believed: the theta against one sweep of the problem (compiled here, or
          // the solution's own table with its rows checked) under the recorded gamma. The model
          // may be Python's, which the compile's threads call under the GIL.
          VerifyOptions check;
          check.variants = {std::string(to_string(s.result().variant))};
          const py::gil_scoped_release unlocked;
          (void)verify_solution(dir, problem->problem, check);
        }
        auto h = std::make_shared<ResultHandle>();
        h->problem = std::move(problem);
        h->result = std::move(s.results.at(s.chosen));
        return h;
      },
      "dir"_a, "variant"_a = "", "problem"_a = py::none(), "verify"_a = true,
      "Reads a solution written by fuzzyq.save or `fuzzyq solve` and returns the Result of "
      "`variant` (default: serial when present, else parallel, else the first saved). Its problem "
      "is rebuilt from the problem file the solution records, or is `problem` when given (a "
      "model written in Python records none); either way the solution is refused unless it was "
      "solved for that model (name, parameters, definition), partition and actions, and every "
      "value is checked against its checksums. Then, unless verify=False, what can be recomputed "
      "is: one sweep of the problem (its table compiled, or the solution's saved table with a "
      "sample of its rows recompiled) under the recorded gamma must not prove theta farther "
      "from the fixed point than the bound it records (fuzzyq.InputError naming both).");
}

}  // namespace fuzzyq::python
