// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzzyq/problem.hpp"
#include "fuzzyq/solver.hpp"

namespace fuzzyq {

// A saved solution is a directory (docs/FORMATS.md): results.json, the metadata, and one
// theta-<variant>.npy per variant solved. It is identified by what it contains: the model's name,
// parameters and definition, the centers (and periods) of every state dimension, and the actions.
// Any problem whose model reports the same is the same problem, whatever it is called; a built-in
// model, a model from a problem file and a user's own C++ model are saved and loaded alike.
inline constexpr const char* kSolutionFormat = "fuzzyq-solution";
inline constexpr int kSolutionFormatVersion = 3;

// Writes the solution as one artifact: theta-<variant>.npy for every result and results.json, in a
// temporary directory that then replaces `dir` as a whole (replace_directory, atomic_file.hpp), so
// that `dir` is always either the complete old solution or the complete new one, and no file of an
// old solution (another variant's theta) survives. An existing `dir` must be empty or a solution.
// `problem_file`, when not empty, is the resolved problem file that rebuilds the problem, recorded
// verbatim so that the solution can be solved again from results.json alone. `extra_json`, a JSON
// object's text, is merged into results.json (the command line's compile statistics, say).
// `also(tmp)`, when given, writes more into the same artifact (the command line's compiled table).
// fuzzyq::IoError names the file on I/O failure.
void save_solution(const std::filesystem::path& dir, const Problem& problem,
                   const std::vector<SolveResult>& results, const std::string& problem_file = {},
                   std::string_view extra_json = "{}",
                   const std::function<void(const std::filesystem::path&)>& also = {});

// The files of a solution written into an existing directory, one by one (each atomically,
// results.json last), for composing a larger artifact. `write_theta(path, result)`, when given,
// stands in for write_npy from result.theta (which may then be empty) for each theta file, and
// returns the checksum of the data it wrote (theta_checksum_hex): a distributed solve's ranks
// have written their rows of it themselves, and no rank holds all of it.
using ThetaWriter = std::function<std::string(const std::filesystem::path&, const SolveResult&)>;
void write_solution_files(const std::filesystem::path& dir, const Problem& problem,
                          const std::vector<SolveResult>& results,
                          const std::string& problem_file = {}, std::string_view extra_json = "{}",
                          const ThetaWriter& write_theta = {});

struct Solution {
  std::filesystem::path dir;
  // Every variant saved, with its options, iterations, deltas, stop reason, seconds and threads;
  // theta is read for the chosen one only (the others' stay empty).
  std::vector<SolveResult> results;
  std::size_t chosen = 0;
  std::string problem_file;  // as recorded; empty when none was
  std::string library_version;

  [[nodiscard]] const SolveResult& result() const { return results.at(chosen); }
};

// Loads dir/results.json for `problem` and the theta of `variant` ("": serial when present, else
// parallel, else the first variant saved). std::invalid_argument, naming the file and the field,
// refuses a file of another format or version, a problem whose model, parameters, definition,
// centers, periods or actions differ from `problem`'s, a theta file outside dir, and a theta of the
// wrong shape.
[[nodiscard]] Solution load_solution(const std::filesystem::path& dir, const Problem& problem,
                                     std::string_view variant = {});

// The problem file a solution recorded (empty when none), to rebuild its problem before
// load_solution. std::invalid_argument when dir holds no readable results.json.
[[nodiscard]] std::string recorded_problem_file(const std::filesystem::path& dir);
// The solve plan DIR/results.json records (its "solve_plan", as JSON text), read as the rest of it
// is (its checksum checked); empty when it records none (an older solution, or one saved from
// Python without a solve).
[[nodiscard]] std::string recorded_solve_plan(const std::filesystem::path& dir);

}  // namespace fuzzyq
