// SPDX-License-Identifier: MIT
// libFuzzer target: the checkpoint reader, on a checkpoint of the car on the hill's parallel
// solve after 3 sweeps and a serial solve in the value order from its theta, after 3 more, with one
// of its files (checkpoint.json, a theta or the serial solve's visit order) replaced by the input.
// It must give starts a solve continues from, or refuse with one of the library's errors; never
// crash, hang or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "fuzz_files.hpp"
#include "fuzzyq/checkpoint_files.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/transition_compiler.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzzyq::ProblemDefinition def = fuzzyq::builtin_definition("car-on-hill");
  static const fuzzyq::CompiledModel table = fuzzyq::compile_model(def.problem, {1, {}, {}, {}});
  static const fuzzyq::SolverOptions options = [] {
    fuzzyq::SolverOptions o = def.options;
    o.max_iter = 3;
    o.threads = 1;
    o.serial_order = fuzzyq::SerialOrder::value;  // the parallel variant has no row order
    return o;
  }();
  static fuzzyq::fuzz::MutatedDirectory dirs("checkpoint", [](const std::filesystem::path& dir) {
    const auto parallel = fuzzyq::solve(table, fuzzyq::Variant::parallel, options);
    fuzzyq::SolveStart warm;
    warm.theta = parallel.theta;
    const auto serial = fuzzyq::solve(table, fuzzyq::Variant::serial, options, {}, warm);
    fuzzyq::write_checkpoint(dir, def.problem, options,
                             {{fuzzyq::Variant::parallel, 1, fuzzyq::continue_from(parallel)},
                              {fuzzyq::Variant::serial, 1, fuzzyq::continue_from(serial)}});
  });
  try {
    const auto entries = fuzzyq::read_checkpoint(dirs.with(data, size), def.problem, options);
    fuzzyq::SolverOptions more = options;
    more.max_iter = 4;
    for (const fuzzyq::CheckpointEntry& e : entries) {
      const fuzzyq::SolveResult r = fuzzyq::solve(table, e.variant, more, {}, e.start);
      if (r.theta.size() != table.rows()) __builtin_trap();
    }
  } catch (const fuzzyq::NumericalFailure&) {
  } catch (const fuzzyq::IoError&) {
  } catch (const std::invalid_argument&) {  // InputError, and the solver's checks of a start
  }
  return 0;
}
