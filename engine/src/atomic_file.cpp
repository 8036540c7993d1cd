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
  // Renaming over a device, a directory or a pipe would replace it with a plain file (a run with
  // --out /dev/null once did that to /dev/null): only plain files are replaced.
  std::error_code ec;
  const auto status = std::filesystem::symlink_status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw IoError(fmt::format(
        "could not write '{}': it exists and is not a regular file, so it is not replaced",
        path.string()));
  }
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = path;
  tmp += fmt::format(".tmp.{}.{}", static_cast<long>(::getpid()), counter.fetch_add(1));
  try {
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw IoError(fmt::format("cannot open '{}' for writing", tmp.string()));
      write(out);
      out.flush();
      if (!out) throw IoError(fmt::format("writing '{}' failed", tmp.string()));
    }
    sync_path(tmp, false);
    std::filesystem::rename(tmp, path);
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw IoError(fmt::format("could not write '{}': {}", path.string(), e.what()));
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
    if (exists) {
      if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
        throw IoError(fmt::format("cannot replace '{}': {}", dir.string(), std::strerror(errno)));
      }
    } else {
      fs::rename(tmp, target);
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
