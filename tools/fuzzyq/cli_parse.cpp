// SPDX-License-Identifier: MIT
#include "cli_parse.hpp"

#include <spdlog/spdlog.h>

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <ios>

#include "checkpointer.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/memory.hpp"
#include "fuzzyq/solver_options.hpp"

namespace fuzzyq::cli {

int exit_status(const std::exception& e) noexcept {
  if (const auto* i = dynamic_cast<const Interrupted*>(&e)) return 128 + i->signal();
  if (dynamic_cast<const UsageError*>(&e) != nullptr) return kExitUsage;
  if (dynamic_cast<const InputError*>(&e) != nullptr) return kExitInput;
  if (dynamic_cast<const NumericalFailure*>(&e) != nullptr) return kExitNumerical;
  if (dynamic_cast<const IoError*>(&e) != nullptr) return kExitIo;
  if (dynamic_cast<const ResourceError*>(&e) != nullptr) return kExitMemory;
  if (dynamic_cast<const std::filesystem::filesystem_error*>(&e) != nullptr) return kExitIo;
  if (dynamic_cast<const std::ios_base::failure*>(&e) != nullptr) return kExitIo;
  // A value the library refused that no command checked first: still a bad value given.
  if (dynamic_cast<const std::invalid_argument*>(&e) != nullptr) return kExitUsage;
  return kExitInternal;
}

namespace {

// The nearest existing ancestor of `absolute` (itself when it exists), which must be a directory
// this process may create files in; the rest of the path is created when writing.
std::filesystem::path writable_ancestor(const std::filesystem::path& absolute,
                                        const std::string& flag, const std::string& value) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path existing = absolute;
  while (!fs::exists(existing, ec) && existing.has_parent_path() &&
         existing != existing.root_path())
    existing = existing.parent_path();
  if (!fs::is_directory(existing, ec)) {
    throw UsageError(
        fmt::format("{} '{}': '{}' exists and is not a directory", flag, value, existing.string()));
  }
  // access() says yes to root everywhere, and nothing about file systems that refuse new files
  // (/proc, a read-only mount): a file is created there and removed at once, which is the test.
  const fs::path probe = existing / fmt::format(".fuzzyq-write-probe.{}", ::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    throw IoError(fmt::format("{} '{}': cannot write in '{}' ({})", flag, value, existing.string(),
                              std::strerror(errno)));
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return existing;
}

std::filesystem::path absolute_output(const std::filesystem::path& path, const std::string& flag) {
  if (path.empty()) throw UsageError(fmt::format("{} is empty", flag));
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec).lexically_normal();
  if (ec) throw IoError(fmt::format("{} '{}': {}", flag, path.string(), ec.message()));
  if (absolute == absolute.root_path()) {
    throw UsageError(fmt::format("{} '{}' is the root directory: give a directory of its own", flag,
                                 path.string()));
  }
  return absolute;
}

}  // namespace

void check_output_dir(const std::filesystem::path& dir, const std::string& flag,
                      const std::string& marker) {
  namespace fs = std::filesystem;
  const fs::path absolute = absolute_output(dir, flag);
  // Nothing is created here, so that a command refused later leaves no trace.
  std::error_code ec;
  if (fs::exists(absolute, ec) && !fs::is_directory(absolute, ec)) {
    throw UsageError(fmt::format("{} '{}' exists and is not a directory", flag, dir.string()));
  }
  const fs::path existing = writable_ancestor(absolute, flag, dir.string());
  if (existing == absolute && !fs::is_empty(existing, ec) && !fs::exists(existing / marker, ec)) {
    throw InputError(fmt::format(
        "{} '{}' holds files that are not a previous output of this command (no {}); it is not "
        "replaced: give a new or empty directory",
        flag, dir.string(), marker));
  }
}

void check_output_files(const std::filesystem::path& out, const std::filesystem::path& csv) {
  check_output_file(out, "--out");
  if (csv.empty()) return;
  check_output_file(csv, "--csv");
  if (std::filesystem::absolute(csv).lexically_normal() ==
      std::filesystem::absolute(out).lexically_normal()) {
    throw UsageError(fmt::format("--csv '{}' is the --out file too", csv.string()));
  }
}

void check_output_file(const std::filesystem::path& file, const std::string& flag) {
  namespace fs = std::filesystem;
  const fs::path absolute = absolute_output(file, flag);
  std::error_code ec;
  const auto status = fs::symlink_status(absolute, ec);
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    throw UsageError(fmt::format("{} '{}' exists and is not a regular file: it is not replaced",
                                 flag, file.string()));
  }
  (void)writable_ancestor(absolute.parent_path(), flag, file.string());
}

std::size_t parse_bytes(const std::string& text, const std::string& flag) {
  try {
    return parse_memory_size(text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("{} {}", flag, e.what()));
  }
}

void check_memory(std::size_t need, const std::string& detail, const std::string& max_memory) {
  if (max_memory.empty()) {
    fuzzyq::check_memory(need, detail, std::nullopt, "--max-memory");
  } else {
    fuzzyq::check_memory(need, detail, parse_bytes(max_memory, "--max-memory"),
                         "--max-memory " + max_memory);
  }
}

CLI::Validator non_empty(const std::string& flag) {
  return CLI::Validator(
      [flag](std::string& value) {
        return value.empty() ? fmt::format("{} is empty: give a value or leave it out", flag)
                             : std::string();
      },
      "", "non-empty");
}

void throw_for_flag(const std::invalid_argument& refused, const OptionFlags& flags) {
  const std::string_view what = refused.what();
  // A model's or a file's mistake found during the work (an InputError) stays one: status 3, not
  // a bad option.
  if (dynamic_cast<const InputError*>(&refused) != nullptr) throw InputError(std::string(what));
  const std::size_t end = what.find_first_of(" :");
  const std::string_view name = what.substr(0, end);
  for (const auto& [option, flag] : flags) {
    if (name == option) throw UsageError(fmt::format("{}: {}", flag, what));
  }
  throw UsageError(std::string(what));
}

void rethrow_in(const std::string& context) {
  try {
    throw;
  } catch (const UsageError& e) {
    throw UsageError(context.empty() ? std::string(e.what())
                                     : fmt::format("{}: {}", context, e.what()));
  } catch (const InputError&) {
    fuzzyq::rethrow_in(context);
  } catch (const std::invalid_argument& e) {
    // A value the library refused: the command line's usage error.
    throw UsageError(context.empty() ? std::string(e.what())
                                     : fmt::format("{}: {}", context, e.what()));
  } catch (...) {
    fuzzyq::rethrow_in(context);
  }
}

std::vector<double> parse_state(const std::string& text, const std::string& flag,
                                const Problem& problem) {
  std::vector<double> x = parse_numbers(text, flag, problem.model->state_dim());
  const Box box = problem.model->state_bounds();
  const auto names = problem.model->state_names();
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (problem.partition.dim(k).is_periodic()) continue;
    if (!(x[k] >= box.lower[k] && x[k] <= box.upper[k])) {
      throw UsageError(fmt::format(
          "{} '{}': {} = {} lies outside the model's bounds [{}, {}] (the model would clip it "
          "there)",
          flag, text, names[k], x[k], box.lower[k], box.upper[k]));
    }
  }
  return x;
}

std::vector<double> parse_numbers(const std::string& text, const std::string& flag,
                                  std::size_t expected) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size() ||
        !std::isfinite(v)) {
      throw UsageError(fmt::format("{} '{}': component {} ('{}') is not a finite number", flag,
                                   text, values.size() + 1, item));
    }
    values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (expected != 0 && values.size() != expected) {
    throw UsageError(fmt::format("{} '{}' has {} components; {} are needed", flag, text,
                                 values.size(), expected));
  }
  return values;
}

std::vector<std::size_t> parse_counts(const std::string& text, const std::string& flag,
                                      std::size_t expected, std::size_t minimum) {
  std::vector<std::size_t> counts;
  std::size_t k = 0;
  for (double v : parse_numbers(text, flag, expected)) {
    ++k;
    if (v != std::floor(v) || v < static_cast<double>(minimum) || v > 1e9) {
      throw UsageError(fmt::format("{} '{}': component {} ({}) must be a whole number >= {}", flag,
                                   text, k, v, minimum));
    }
    counts.push_back(static_cast<std::size_t>(v));
  }
  return counts;
}

}  // namespace fuzzyq::cli
