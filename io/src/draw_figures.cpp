// SPDX-License-Identifier: MIT
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/figures.hpp"
#include "fuzzyq/log.hpp"

extern char** environ;

namespace fuzzyq {

namespace {

// The running program's directory, or empty when /proc does not say.
std::filesystem::path program_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : exe.parent_path();
}

// Runs args[0] (looked up on PATH unless it has a slash) with `args`, and returns its exit status;
// with `captured`, its stderr goes there instead of to ours (for short messages only: it is read
// after the child ends). IoError when it cannot be started or is killed.
int run(const std::vector<std::string>& args, std::string* captured = nullptr) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int pipe_fds[2] = {-1, -1};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (captured != nullptr) {
    if (pipe(pipe_fds) != 0) throw IoError(fmt::format("pipe: {}", std::strerror(errno)));
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], 2);
    posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  }
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (captured != nullptr) close(pipe_fds[1]);
  if (err != 0) {
    if (captured != nullptr) close(pipe_fds[0]);
    throw IoError(fmt::format("cannot run the Python interpreter '{}': {}{}", args[0],
                              std::strerror(err),
                              err == ENOENT ? " (not on PATH; name one with DrawOptions::python "
                                              "or fuzzyq plot --python)"
                                            : ""));
  }
  if (captured != nullptr) {
    char buffer[4096];
    ssize_t n = 0;
    while ((n = read(pipe_fds[0], buffer, sizeof buffer)) > 0 || (n < 0 && errno == EINTR)) {
      if (n > 0) captured->append(buffer, static_cast<std::size_t>(n));
    }
    close(pipe_fds[0]);
    while (!captured->empty() && captured->back() == '\n') captured->pop_back();
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw IoError(fmt::format("waiting for '{}': {}", args[0], std::strerror(errno)));
  }
  if (WIFSIGNALED(status)) {
    throw IoError(
        fmt::format("'{}' was killed by signal {}", fmt::join(args, " "), WTERMSIG(status)));
  }
  return WEXITSTATUS(status);
}

}  // namespace

void check_formats(const std::string& formats) {
  static constexpr std::array<std::string_view, 5> kKnown = {"png", "svg", "pdf", "eps", "ps"};
  std::size_t start = 0;
  bool any = false;
  while (start <= formats.size()) {
    const std::size_t comma = std::min(formats.find(',', start), formats.size());
    const std::string_view f = std::string_view(formats).substr(start, comma - start);
    if (std::find(kKnown.begin(), kKnown.end(), f) == kKnown.end()) {
      throw std::invalid_argument(fmt::format(
          "formats '{}': '{}' is not one of png, svg, pdf, eps, ps (matplotlib's vector and PNG "
          "writers)",
          formats, f));
    }
    any = true;
    start = comma + 1;
  }
  if (!any) throw std::invalid_argument("formats is empty: give png, svg, pdf, eps or ps");
}

std::filesystem::path find_plot_script(const std::filesystem::path& given) {
  if (!given.empty()) {
    if (!std::filesystem::is_regular_file(given))
      throw IoError(fmt::format("the plot script '{}' does not exist", given.string()));
    return given;
  }
  if (const char* env = std::getenv("FUZZYQ_PLOT_SCRIPT"); env != nullptr && *env != '\0') {
    if (!std::filesystem::is_regular_file(env)) {
      throw IoError(fmt::format("the plot script '{}' ($FUZZYQ_PLOT_SCRIPT) does not exist", env));
    }
    return env;
  }
  // A program's own share/fuzzyq first (an installed prefix, wherever it was moved); then, for a
  // program of this build tree (the tests, the command line before an install), the source
  // tree's script rather than one an older install left; then the installed one. A program
  // outside the build tree never draws with a source tree it may not have. (Python passes the
  // copy its package carries.)
  std::vector<std::filesystem::path> places;
  const auto dir = program_dir();
  const std::string build_dir = FUZZYQ_BUILD_DIR;
  const bool in_build_tree = !dir.empty() && dir.string().starts_with(build_dir + "/");
  if (!dir.empty()) places.push_back(dir.parent_path() / "share" / "fuzzyq" / "plot.py");
  if (in_build_tree) places.emplace_back(FUZZYQ_SOURCE_PLOT_SCRIPT);
  places.emplace_back(FUZZYQ_INSTALLED_PLOT_SCRIPT);
  for (const auto& p : places) {
    if (std::filesystem::is_regular_file(p)) return p;
  }
  std::vector<std::string> shown;
  for (const auto& p : places) shown.push_back(p.string());
  throw IoError(
      fmt::format("cannot find the plot script plot.py (looked in {}); set "
                  "$FUZZYQ_PLOT_SCRIPT or pass the script",
                  fmt::join(shown, ", ")));
}

DrawOptions resolve_drawing(const DrawOptions& options) {
  check_formats(options.formats);
  const std::filesystem::path script = find_plot_script(options.script);
  // Before the directory is touched: an interpreter that is missing or lacks numpy or matplotlib
  // is named with what it lacks (plot.py --check prints it). Unless told, PATH's python3 (a venv's
  // or conda's), else the system's.
  std::vector<std::string> candidates = {options.python};
  if (options.python.empty()) candidates = {"python3", "/usr/bin/python3"};
  std::string python;
  std::vector<std::string> refusals;
  for (const std::string& candidate : candidates) {
    try {
      std::string said;
      const int status = run({candidate, script.string(), "--check"}, &said);
      if (status == 0) {
        python = candidate;
        break;
      }
      refusals.push_back(
          said.empty() ? fmt::format("'{}': plot.py --check exited {}", candidate, status) : said);
    } catch (const IoError& e) {
      refusals.push_back(e.what());
    }
  }
  if (python.empty()) {
    throw IoError(fmt::format(
        "no Python interpreter can draw the figures: {}; install numpy and matplotlib (Debian's "
        "python3-numpy and python3-matplotlib, or pip's) or name an interpreter that has them",
        fmt::join(refusals, "; ")));
  }
  DrawOptions resolved = options;
  resolved.python = python;
  resolved.script = script;
  resolved.resolved = true;
  return resolved;
}

void draw_figures(const std::filesystem::path& out, const std::string& data,
                  const DrawOptions& given) {
  const DrawOptions options = given.resolved ? given : resolve_drawing(given);
  const std::string& python = options.python;
  const std::filesystem::path& script = options.script;
  replace_directory(
      out,
      [](const std::filesystem::path& dir) {
        return std::filesystem::exists(dir / "plot-data.json");
      },
      [&](const std::filesystem::path& tmp) {
        const auto data_file = tmp / "plot-data.json";
        write_file_atomically(data_file, [&](std::ostream& o) { o << data << '\n'; });
        const std::vector<std::string> args = {python,       script.string(), data_file.string(),
                                               tmp.string(), "--formats",     options.formats};
        logger()->info("drawing: {}", fmt::join(args, " "));
        if (const int status = run(args); status != 0) {
          throw IoError(
              fmt::format("the plot script failed (exit {}): {}", status, fmt::join(args, " ")));
        }
      });
  logger()->info("figures in {}", out.string());
}

}  // namespace fuzzyq
