// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <utility>
#include <vector>

namespace fuzzyq {

// Writes a file so that readers see either the old one or the complete new one: `write` fills a
// temporary file beside `path`, which is renamed over `path` only once it is closed without error.
// Missing parent directories are created. A path that exists and is not a regular file (a device,
// a directory, a symbolic link) is refused before anything is written. The file is flushed to disk
// (fsync) before the rename. On any failure the temporary is removed and fuzzyq::IoError names the
// path. Temporaries are hidden siblings (".NAME.fuzzyq-tmp.PID.N"); those of killed runs are
// removed by the next write of the same file.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

// Several files written as one step of a command (evaluate's JSON and CSV): every file is written
// in full and synced to disk as a temporary before the first is renamed into place, so a failure
// while writing any of them (a full disk, an unwritable directory, a throwing writer) leaves none
// of them changed. The renames themselves are one system call each; only a kill between two of
// them can leave the new first file beside the old second one, which is why outputs that must be
// consistent go into one directory (replace_directory) instead.
using FileWriter = std::pair<std::filesystem::path, std::function<void(std::ostream&)>>;
void write_files_atomically(const std::vector<FileWriter>& files);

// Replaces the directory `dir` as a whole: `fill(tmp)` writes the new contents into a fresh
// temporary sibling directory, which is synced to disk and then exchanged with `dir` in one step
// (Linux renameat2 RENAME_EXCHANGE; a plain rename when `dir` does not exist), so that at every
// instant `dir` is either the complete old directory or the complete new one; the old contents are
// removed afterwards. If `fill` throws, the temporary is removed and `dir` is untouched.
// Temporaries left by killed runs (whose process is gone) are removed first.
//
// `is_ours(dir)` must say whether an existing, non-empty `dir` is a previous output that may be
// replaced (for example: it holds a results.json); anything else is refused with a
// fuzzyq::InputError, so that no user's directory is ever deleted. IoError for failures to write.
void replace_directory(const std::filesystem::path& dir,
                       const std::function<bool(const std::filesystem::path&)>& is_ours,
                       const std::function<void(const std::filesystem::path&)>& fill);

}  // namespace fuzzyq
