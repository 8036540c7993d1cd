// SPDX-License-Identifier: MIT
#pragma once

// The pieces of the extension module fuzzyq._fuzzyq, one file each: problems (built-ins, problem
// files, a problem's centres and actions), python_model (a model written in numpy), results (a
// solve's numbers and theta without a copy, policies over batches of states), solve (the solvers,
// with the GIL released, progress callbacks and Ctrl-C), files (solutions in the library's format)
// and figures (figure data and drawings).
#include <pybind11/pybind11.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "fuzzyq/compiled_model.hpp"
#include "fuzzyq/policy.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/solve_job.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace fuzzyq::python {

// A thread count as a keyword argument (compile's, load_table's): pybind11's own refusal of a
// float names neither the keyword nor the value, so this type's caster raises solve's TypeError
// ("threads = 2.5: an int expected, not float") and still shows `int` in the signature.
struct Threads {
  int value = 0;
};

// A problem as Python holds it: shared, so that results and policies keep it alive.
using ProblemHandle = std::shared_ptr<ProblemDefinition>;

// A solve's result and the problem it belongs to (its policies read the problem's partition);
// the policies are made on first use and kept.
struct ResultHandle {
  ProblemHandle problem;
  SolveResult result;
  double compile_seconds = 0.0;  // of the table this result was solved on (shared by solve_all's)
  std::optional<WarmStartRecord> warm_start;
  std::string solve_plan;  // results.json's solve_plan, JSON text; empty for a loaded solution
  std::unique_ptr<GreedyPolicy> greedy;
  std::unique_ptr<InterpolatedPolicy> interpolated;
};

// A compiled problem (fuzzyq.Table): shared, so that solves on it keep it alive.
struct TableHandle {
  ProblemHandle problem;
  std::shared_ptr<const CompiledModel> table;
  double compile_seconds = 0.0;
};

// What a compile warns about (CompileOptions::on_warning, from its threads), kept until Python's
// thread raises each as fuzzyq.BoundsWarning at the caller's line (tables.cpp).
class CompileWarnings {
 public:
  [[nodiscard]] std::function<void(const std::string&)> sink();
  void raise();  // with the GIL

 private:
  std::mutex mutex_;
  std::vector<std::string> warnings_;
};

// The warm start record as Python's Result.warm_start gives it: a dict, or None (results.cpp).
[[nodiscard]] pybind11::object warm_start_dict(const std::optional<WarmStartRecord>& record);

// Compiles the problem without the GIL, stopped by Ctrl-C (KeyboardInterrupt), and raises the
// compile's out-of-bounds warnings as fuzzyq.BoundsWarning once it is done (tables.cpp).
[[nodiscard]] std::shared_ptr<TableHandle> compile_table(const ProblemHandle& problem,
                                                         CompileOptions options);

// max_memory= as Python gives it: None, a number of bytes, or a size such as '8G' (solve.cpp).
[[nodiscard]] std::optional<std::size_t> memory_limit(const pybind11::object& value);

// The (args, kwargs) fuzzyq.model_problem made a problem from, for pickling it by reference to its
// functions; None for a problem whose model is not written in Python (python_model.cpp).
[[nodiscard]] pybind11::object model_rebuild(const ProblemDefinition& d);

// A Result's pickled state and back (files.cpp): its problem, the files of its solution saved to a
// scratch directory, and what results.json does not hold (compile seconds, plan, warm start).
[[nodiscard]] pybind11::tuple result_state(const ResultHandle& r);
[[nodiscard]] std::shared_ptr<ResultHandle> result_from_state(const pybind11::tuple& state);

void bind_problems(pybind11::module_& m);
void bind_models(pybind11::module_& m);
void bind_results(pybind11::module_& m);
void bind_solve(pybind11::module_& m);
void bind_files(pybind11::module_& m);
void bind_figures(pybind11::module_& m);
void bind_integrators(pybind11::module_& m);
void bind_tables(pybind11::module_& m);

}  // namespace fuzzyq::python

namespace pybind11::detail {
template <>
struct type_caster<fuzzyq::python::Threads> {
  PYBIND11_TYPE_CASTER(fuzzyq::python::Threads, const_name("int"));
  bool load(handle src, bool) {
    // A bool is an int to Python, never a thread count.
    if (PyLong_Check(src.ptr()) == 0 || PyBool_Check(src.ptr()) != 0) {
      throw type_error("threads = " + repr(src).cast<std::string>() + ": an int expected, not " +
                       type::handle_of(src).attr("__name__").cast<std::string>());
    }
    value.value = src.cast<int>();
    return true;
  }
  static handle cast(fuzzyq::python::Threads t, return_value_policy, handle) {
    return PyLong_FromLong(t.value);
  }
};
}  // namespace pybind11::detail
