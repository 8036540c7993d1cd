// SPDX-License-Identifier: MIT
// libFuzzer target: the table loader, on a saved table of the car on the hill (stencil and CSR
// layouts) with one of its files (table.json or an array) replaced by the input. It must load a
// table that fits the problem, on which a sweep runs, or refuse with one of the library's errors;
// never crash, hang or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz_files.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/problems/problem_file.hpp"
#include "fuzzyq/solver.hpp"
#include "fuzzyq/table_files.hpp"
#include "fuzzyq/transition_compiler.hpp"

namespace {

const fuzzyq::Problem& problem() {
  static const fuzzyq::Problem p = fuzzyq::builtin_definition("car-on-hill").problem;
  return p;
}

fuzzyq::fuzz::MutatedDirectory saved(fuzzyq::Layout layout) {
  return fuzzyq::fuzz::MutatedDirectory(
      std::string("table-") + std::string(fuzzyq::to_string(layout)),
      [&](const std::filesystem::path& dir) {
        fuzzyq::CompileOptions o;
        o.threads = 1;
        o.layout = layout;
        fuzzyq::write_table(dir, problem(), fuzzyq::compile_model(problem(), o));
      });
}

}  // namespace

// The first byte's top bit picks the layout, the rest of it the file.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static fuzzyq::fuzz::MutatedDirectory stencil = saved(fuzzyq::Layout::stencil);
  static fuzzyq::fuzz::MutatedDirectory csr = saved(fuzzyq::Layout::csr);
  auto& dirs = size > 0 && (data[0] & 0x80) != 0 ? csr : stencil;
  try {
    const fuzzyq::CompiledModel table = fuzzyq::read_table(dirs.with(data, size), problem());
    fuzzyq::SolverOptions o;
    o.max_iter = 1;
    o.threads = 1;
    const fuzzyq::SolveResult r = fuzzyq::solve(table, fuzzyq::Variant::parallel, o);
    if (r.theta.size() != table.rows()) __builtin_trap();
  } catch (const fuzzyq::NumericalFailure&) {
  } catch (const fuzzyq::IoError&) {
  } catch (const std::invalid_argument&) {  // InputError, and the tables' own validation
  }
  return 0;
}
