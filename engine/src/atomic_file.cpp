// SPDX-License-Identifier: MIT
#include "fuzzyq/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <atomic>
#include <fstream>
#include <stdexcept>

#include "fuzzyq/errors.hpp"

namespace fuzzyq {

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
    std::filesystem::rename(tmp, path);
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw IoError(fmt::format("could not write '{}': {}", path.string(), e.what()));
  }
}

}  // namespace fuzzyq
