// SPDX-License-Identifier: MIT
// fuzzyq.compile, fuzzyq.Table, fuzzyq.save_table and fuzzyq.load_table: compile once, solve many
// (changing gamma or delta calls the model no more), the same files as the command line's
// --save-table / --table. The compile runs without the GIL and stops on Ctrl-C; what it finds
// outside the state bounds comes back as fuzzyq.BoundsWarning (or InputError when strict).
#include <fmt/format.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "fuzzyq/memory.hpp"
#include "fuzzyq/solve_option_table.hpp"
#include "fuzzyq/table_files.hpp"
#include "fuzzyq/thread_count.hpp"
#include "fuzzyq/transition_compiler.hpp"
#include "interruption.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace fuzzyq::python {

namespace {

PyObject* bounds_warning = nullptr;  // fuzzyq.BoundsWarning, kept alive by the module

}  // namespace

std::function<void(const std::string&)> CompileWarnings::sink() {
  return [this](const std::string& w) {
    const std::lock_guard lock(mutex_);
    warnings_.push_back(w);
  };
}

void CompileWarnings::raise() {
  std::vector<std::string> warnings;
  {
    const std::lock_guard lock(mutex_);
    warnings.swap(warnings_);
  }
  for (const std::string& w : warnings) {
    if (PyErr_WarnEx(bounds_warning, w.c_str(), 2) < 0) throw py::error_already_set();
  }
}

std::shared_ptr<TableHandle> compile_table(const ProblemHandle& problem, CompileOptions options) {
  CompileWarnings warnings;
  options.on_warning = warnings.sink();
  const auto began = std::chrono::steady_clock::now();
  std::optional<CompiledModel> table = interruptibly([&](const auto& stop) {
    CompileOptions c = options;
    c.stop_requested = stop;
    return std::optional<CompiledModel>(compile_model(problem->problem, c));
  });
  auto h = std::make_shared<TableHandle>();
  h->problem = problem;
  h->table = std::make_shared<const CompiledModel>(std::move(*table));
  h->compile_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  warnings.raise();
  return h;
}

void bind_tables(py::module_& m) {
  // pybind11 keeps the docstring's pointer: the text lives as long as the module.
  static const std::string compile_doc = fmt::format(
      "Compiles the problem into a Table: the model called once for every centre and action, in "
      "parallel without the GIL (Ctrl-C stops it). layout (None: 'auto'): {}. Next states outside "
      "the state bounds raise fuzzyq.BoundsWarning (an InputError with strict_bounds=True). "
      "max_memory (bytes, or a str such as '8G'; default the memory available) refuses a compile "
      "estimated above it with a MemoryError, before anything large is allocated.",
      option_help(solve_option("layout")));
  bounds_warning = PyErr_NewExceptionWithDoc(
      "fuzzyq.BoundsWarning",
      "Next states outside the model's state bounds, which the partition saturates at its outer "
      "centres: the count, the share and the first sample. strict_bounds=True (or out_of_bounds "
      "= 'error' on the problem) makes it an InputError; out_of_bounds = 'ignore' silences it.",
      PyExc_UserWarning, nullptr);
  m.attr("BoundsWarning") = py::reinterpret_steal<py::object>(bounds_warning);

  py::class_<TableHandle, std::shared_ptr<TableHandle>>(
      m, "Table",
      "A compiled problem: every centre's next state under every action, as memberships, with "
      "its reward, made by fuzzyq.compile or read by fuzzyq.load_table. fuzzyq.solve and "
      "solve_all take it in place of the problem and solve without calling the model again.")
      .def_property_readonly("problem", [](const TableHandle& t) { return t.problem; })
      .def_property_readonly("layout",
                             [](const TableHandle& t) { return to_string(t.table->layout()); })
      .def_property_readonly("rows", [](const TableHandle& t) { return t.table->rows(); })
      .def_property_readonly("states", [](const TableHandle& t) { return t.table->states(); })
      .def_property_readonly("actions", [](const TableHandle& t) { return t.table->actions(); })
      .def_property_readonly(
          "bytes", [](const TableHandle& t) { return t.table->bytes(); }, "its size in memory")
      .def_property_readonly(
          "compile_seconds", [](const TableHandle& t) { return t.compile_seconds; },
          "what the compile took (0 for a loaded table)")
      .def("__repr__", [](const TableHandle& t) {
        return fmt::format("<fuzzyq.Table of '{}': {} rows, {}, {:.1f} MiB>",
                           t.problem->problem.name, t.table->rows(), to_string(t.table->layout()),
                           static_cast<double>(t.table->bytes()) / (1024.0 * 1024.0));
      });

  m.def(
      "compile",
      [](const ProblemHandle& problem, const std::optional<std::string>& layout, Threads threads,
         bool strict_bounds, const py::object& max_memory) {
        CompileOptions c;
        c.threads = usable_threads(threads.value, false, "threads =");
        const ThreadCap thread_cap(c.threads);
        c.strict_bounds = strict_bounds;
        if (layout && *layout != "auto") c.layout = parse_layout(*layout);
        const Layout chosen = c.layout.value_or(auto_layout(problem->problem));
        const MemoryEstimate need = estimate_memory(problem->problem, chosen);
        const std::optional<std::size_t> limit = memory_limit(max_memory);
        check_memory(need.peak_bytes,
                     fmt::format("the {} table and its samples while compiling", to_string(chosen)),
                     limit,
                     limit ? "max_memory = " + py::str(max_memory).cast<std::string>()
                           : std::string("max_memory"));
        return compile_table(problem, c);
      },
      "problem"_a, py::kw_only(), "layout"_a = py::none(), "threads"_a = 0,
      "strict_bounds"_a = false, "max_memory"_a = py::none(), compile_doc.c_str());
  m.def(
      "save_table",
      [](const TableHandle& table, const std::filesystem::path& dir) {
        const py::gil_scoped_release unlocked;
        write_table(dir, table.problem->problem, *table.table);
      },
      "table"_a, "dir"_a,
      "Writes the table to `dir` (table.json and .npy arrays, docs/FORMATS.md), replacing a table "
      "there atomically: the files `fuzzyq solve --table` and fuzzyq.load_table read.");
  m.def(
      "load_table",
      [](const std::filesystem::path& dir, const ProblemHandle& problem,
         const std::optional<std::size_t>& check_rows, Threads threads) {
        auto h = std::make_shared<TableHandle>();
        h->problem = problem;
        {
          // A model written in Python recompiles the checked rows on worker threads that take the
          // GIL for each call.
          const py::gil_scoped_release unlocked;
          h->table = std::make_shared<const CompiledModel>(
              read_table(dir, problem->problem, check_rows, threads.value));
        }
        return h;
      },
      "dir"_a, "problem"_a, py::kw_only(), "check_rows"_a = py::none(), "threads"_a = 0,
      "Reads a table written by fuzzyq.save_table, `fuzzyq compile` or `fuzzyq solve "
      "--save-table` for `problem` (refused for another problem, version or a damaged file). Its "
      "rows are then checked, not believed: check_rows of them (default 1,000 or 1%, every row of "
      "a small table; 0: every row) are recompiled from the model and compared bit for bit.");
}

}  // namespace fuzzyq::python
