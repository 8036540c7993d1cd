// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzzyq/problem.hpp"

namespace fuzzyq::cli {

// A bad command-line value: main() prints it and exits with status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The exit statuses (README): 0 done, 1 an internal error, 2 bad usage (UsageError), 3 invalid
// input (fuzzyq::InputError), 4 a numerical failure (fuzzyq::NumericalFailure), 5 an I/O failure
// (fuzzyq::IoError), 6 refused for memory (fuzzyq::ResourceError), 128 + N stopped by signal N.
enum ExitStatus : int {
  kExitOk = 0,
  kExitInternal = 1,
  kExitUsage = 2,
  kExitInput = 3,
  kExitNumerical = 4,
  kExitIo = 5,
  kExitMemory = 6,
};

// The status for an exception caught by main().
[[nodiscard]] int exit_status(const std::exception& e) noexcept;

// Inside a catch block: the exception being handled again, its message prefixed with `context`
// (an option such as "--theta", or nothing), and of the same kind, so that it keeps its exit
// status; a plain std::invalid_argument (a value the library refused) becomes a UsageError.
[[noreturn]] void rethrow_in(const std::string& context);

// A value the library refused (std::invalid_argument whose message starts with the option's name,
// "gamma = 1.5 is outside [0, 1)"), as a UsageError that also names the flag that gave it:
// "--gamma: gamma = 1.5 is outside [0, 1)". `flags` maps the library's option names to the
// command's flags; a message about an option not among them is passed on as it is.
using OptionFlags = std::vector<std::pair<std::string, std::string>>;
[[noreturn]] void throw_for_flag(const std::invalid_argument& refused, const OptionFlags& flags);

// "1,-2.5,0,0" -> {1, -2.5, 0, 0}; with expected > 0 the count must match. Errors name the flag,
// the text and the offending component.
[[nodiscard]] std::vector<double> parse_numbers(const std::string& text, const std::string& flag,
                                                std::size_t expected = 0);

// A state given on the command line (--x0, --at): parse_numbers with the problem's state size, and
// every component within the model's bounds, except on a periodic dimension (an angle may be given
// as any value). UsageError naming the flag, the component, its value and the bounds otherwise: a
// start outside the box would be clipped into it by the model without a word.
[[nodiscard]] std::vector<double> parse_state(const std::string& text, const std::string& flag,
                                              const Problem& problem);

// "41,41,21,21" -> {41, 41, 21, 21}: whole numbers >= minimum, `expected` of them when > 0.
[[nodiscard]] std::vector<std::size_t> parse_counts(const std::string& text,
                                                    const std::string& flag, std::size_t expected,
                                                    std::size_t minimum);

// Checks before any work that `dir` (the value of `flag`) can receive a command's output, which
// replaces it as a whole: not empty, not the root, not an existing file (UsageError); if it exists
// and holds files, a previous output with `marker` among them (fuzzyq::InputError otherwise: a
// user's directory is never replaced); it or its nearest existing ancestor writable
// (fuzzyq::IoError). Nothing is created.
void check_output_dir(const std::filesystem::path& dir, const std::string& flag,
                      const std::string& marker);

// The same for a file that a command writes (evaluate's --out and --csv): not empty, not an
// existing directory or device (UsageError), its directory or nearest existing ancestor writable
// (fuzzyq::IoError). Nothing is created.
void check_output_file(const std::filesystem::path& file, const std::string& flag);
// The same for a command's JSON output and its optional CSV beside it (empty: none), and that
// they are two files: one would replace the other.
void check_output_files(const std::filesystem::path& out, const std::filesystem::path& csv);

// "8G", "512M", "64K", "1000000" (bytes; K, M, G, T are powers of 1024) -> bytes. UsageError naming
// the flag and the text otherwise.
[[nodiscard]] std::size_t parse_bytes(const std::string& text, const std::string& flag);

// Refuses (fuzzyq::ResourceError) a job whose estimate exceeds --max-memory, or the memory
// available when that is empty; both numbers and the estimate's parts in the message.
void check_memory(std::size_t need, const std::string& detail, const std::string& max_memory);

// A CLI11 check that refuses an empty value (`--grid ''` would otherwise mean "not given").
[[nodiscard]] CLI::Validator non_empty(const std::string& flag);

}  // namespace fuzzyq::cli
