// SPDX-License-Identifier: MIT
#include "fuzzyq/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

#include "fuzzyq/errors.hpp"

namespace fuzzyq {

namespace {

// fsync of a file or directory by path; failures are reported (a full disk shows up here).
void sync_path(const std::filesystem::path& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) {
    throw IoError(
        fmt::format("cannot open '{}' to sync it: {}", path.string(), std::strerror(errno)));
  }
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0)
    throw IoError(fmt::format("syncing '{}' failed: {}", path.string(), std::strerror(err)));
}

// The prefix of a directory's temporary siblings: ".NAME.fuzzyq-tmp."; the pid follows.
std::string temp_prefix(const std::filesystem::path& dir) {
  return fmt::format(".{}.fuzzyq-tmp.", dir.filename().string());
}

// Removes temporaries of `dir` whose process no longer runs (a killed run's).
void remove_stale_temporaries(const std::filesystem::path& dir) {
  std::error_code ec;
  const std::filesystem::path parent = dir.parent_path().empty() ? "." : dir.parent_path();
  const std::string prefix = temp_prefix(dir);
  for (const auto& entry : std::filesystem::directory_iterator(parent, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const std::size_t dot = rest.find('.');
    long pid = 0;
    try {
      pid = std::stol(rest.substr(0, dot));
    } catch (const std::exception&) {
      continue;
    }
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::filesystem::remove_all(entry.path(), ec);
    }
  }
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write) {
  write_files_atomically({{path, write}});
}

void write_files_atomically(const std::vector<FileWriter>& files) {
  namespace fs = std::filesystem;
  if (files.empty()) return;
  // Renaming over a device, a directory or a pipe would replace it with a plain file (a run with
  // --out /dev/null once did that to /dev/null): only plain files are replaced.
  for (const auto& [path, write] : files) {
    std::error_code ec;
    const auto status = fs::symlink_status(path, ec);
    if (!ec && fs::exists(status) && !fs::is_regular_file(status)) {
      throw IoError(fmt::format(
          "could not write '{}': it exists and is not a regular file, so it is not replaced",
          path.string()));
    }
  }
  static std::atomic<unsigned> counter{0};
  std::vector<fs::path> temps;
  std::size_t at = 0, renamed = 0;  // the file being written; the files renamed into place
  try {
    for (; at < files.size(); ++at) {
      const auto& [path, write] = files[at];
      const fs::path file = fs::absolute(path).lexically_normal();
      fs::create_directories(file.parent_path());
      remove_stale_temporaries(file);
      temps.push_back(file.parent_path() / fmt::format("{}{}.{}", temp_prefix(file),
                                                       static_cast<long>(::getpid()),
                                                       counter.fetch_add(1)));
      std::ofstream out(temps.back(), std::ios::binary | std::ios::trunc);
      if (!out) throw IoError(fmt::format("cannot open '{}' for writing", temps.back().string()));
      write(out);
      out.close();
      if (!out) throw IoError(fmt::format("writing '{}' failed", temps.back().string()));
      sync_path(temps.back(), false);
    }
    for (at = 0; at < files.size(); ++at, ++renamed) fs::rename(temps[at], files[at].first);
    at = files.size() - 1;  // a failure to sync the directories is reported for the last file
    for (const fs::path& tmp : temps) sync_path(tmp.parent_path(), true);
  } catch (const std::exception& e) {
    std::error_code ignored;
    for (std::size_t k = renamed; k < temps.size(); ++k) fs::remove(temps[k], ignored);
    throw IoError(fmt::format("could not write '{}': {}", files[at].first.string(), e.what()));
  }
}

void replace_directory(const std::filesystem::path& dir,
                       const std::function<bool(const std::filesystem::path&)>& is_ours,
                       const std::function<void(const std::filesystem::path&)>& fill) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path target = fs::absolute(dir).lexically_normal();
  if (target == target.root_path() || !target.has_filename()) {
    throw InputError(fmt::format("'{}' cannot be replaced as a directory", dir.string()));
  }
  const bool exists = fs::exists(fs::symlink_status(target, ec));
  if (exists) {
    if (!fs::is_directory(fs::symlink_status(target, ec))) {
      throw InputError(fmt::format("'{}' exists and is not a directory", dir.string()));
    }
    if (!fs::is_empty(target, ec) && !is_ours(target)) {
      throw InputError(fmt::format(
          "'{}' holds files that are not a previous output of this command; it is not replaced "
          "(give a new or empty directory)",
          dir.string()));
    }
  }
  fs::create_directories(target.parent_path(), ec);
  if (ec) {
    throw IoError(
        fmt::format("cannot create '{}': {}", target.parent_path().string(), ec.message()));
  }
  remove_stale_temporaries(target);
  static std::atomic<unsigned> counter{0};
  const fs::path tmp =
      target.parent_path() / fmt::format("{}{}.{}", temp_prefix(target),
                                         static_cast<long>(::getpid()), counter.fetch_add(1));
  try {
    fs::create_directory(tmp);
    fill(tmp);
    for (const auto& entry : fs::recursive_directory_iterator(tmp)) {
      if (entry.is_directory()) sync_path(entry.path(), true);
    }
    sync_path(tmp, true);
    // Into place: a new directory only where none is (RENAME_NOREPLACE), otherwise exchanged
    // with the old one. Another writer of the same output may have put its directory there since
    // the check above; it is then replaced like an old output, so that the last writer wins and
    // each writer exits with its own output complete (never a mix, never a raw rename error).
    const bool placed = !exists && ::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(),
                                               RENAME_NOREPLACE) == 0;
    if (!placed) {
      if (!exists && errno != EEXIST && errno != ENOTEMPTY) {
        throw IoError(fmt::format("cannot create '{}': {}", dir.string(), std::strerror(errno)));
      }
      if (!exists && !is_ours(target)) {
        throw InputError(fmt::format(
            "'{}' appeared while this output was being written and holds files that are not an "
            "output of this command; it is not replaced",
            dir.string()));
      }
      if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
        throw IoError(fmt::format("cannot replace '{}': {}", dir.string(), std::strerror(errno)));
      }
    }
    sync_path(target.parent_path(), true);
  } catch (const IoError&) {
    fs::remove_all(tmp, ec);
    throw;
  } catch (const std::filesystem::filesystem_error& e) {
    fs::remove_all(tmp, ec);
    throw IoError(fmt::format("could not write '{}': {}", dir.string(), e.what()));
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  // tmp now holds the old contents (or nothing): gone, and the new directory stays.
  fs::remove_all(tmp, ec);
}

}  // namespace fuzzyq
