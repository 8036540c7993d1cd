// SPDX-License-Identifier: MIT
#pragma once

// A saved solution checked against what can be recomputed (verification.hpp): its table (the one
// saved beside it, its rows recompiled from the model, or compiled afresh) and every variant's
// theta against one sweep of that table under the recorded gamma, which certifies each theta's
// distance from the fixed point and refuses a recorded bound the sweep proves false.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/verification.hpp"

namespace fuzzyq {

struct VariantVerdict {
  std::string variant;
  double gamma = 0.0;
  ThetaVerdict theta;
};

struct SolutionVerdict {
  bool table_saved = false;    // the solution's own table/ was read and checked; else compiled
  TableVerdict table;          // its rows checked (none when compiled: the compile is the model)
  double table_seconds = 0.0;  // reading and checking it, or compiling it
  std::vector<VariantVerdict> variants;
};

struct VerifyOptions {
  std::vector<std::string> variants;  // which variants' thetas; empty: every one saved
  // Rows of a saved table recompiled: table_sample_rows by default, 0 every row.
  std::optional<std::size_t> table_rows;
  int threads = 0;
};

// load_solution's checks for each variant, then the table and the thetas as above.
// fuzzyq::InputError names the file, the variant and the numbers that disagree.
[[nodiscard]] SolutionVerdict verify_solution(const std::filesystem::path& dir,
                                              const Problem& problem,
                                              const VerifyOptions& options = {});

}  // namespace fuzzyq
