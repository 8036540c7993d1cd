// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace fuzzyq {

// The largest text files the library reads whole: a problem file (kilobytes even with every center
// written out) and a JSON record (results.json, checkpoint.json, a wisdom file: kilobytes to a few
// megabytes; the arrays live in .npy files beside them).
inline constexpr std::uintmax_t kMaxProblemFileBytes = std::uintmax_t{16} << 20;
inline constexpr std::uintmax_t kMaxJsonFileBytes = std::uintmax_t{64} << 20;

// The whole of a regular file of at most `max_bytes`, checked before it is opened: /dev/zero, a
// pipe (which would block), a directory or a huge file is refused rather than read. `what` names
// the file in the messages ("problem file", "wisdom file"). fuzzyq::IoError for a file that is
// missing or unreadable, fuzzyq::InputError for one that is not a regular file or too large
// (also when it grows past the bound while being read).
[[nodiscard]] std::string read_text_file(const std::filesystem::path& path,
                                         std::uintmax_t max_bytes, std::string_view what);

}  // namespace fuzzyq
