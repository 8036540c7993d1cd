// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>

namespace fuzzyq {

// Writes a file so that readers see either the old one or the complete new one: `write` fills a
// temporary file beside `path`, which is renamed over `path` only once it is closed without error.
// Missing parent directories are created. A path that exists and is not a regular file (a device,
// a directory, a symbolic link) is refused before anything is written. On any failure the
// temporary is removed and std::runtime_error names the path.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

}  // namespace fuzzyq
