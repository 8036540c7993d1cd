// SPDX-License-Identifier: MIT
#pragma once

// The header of a .npy file, parsed strictly: the Python dict literal that numpy.lib.format
// writes, {'descr': '<f8', 'fortran_order': False, 'shape': (3, 4), }, with exactly those three
// keys in any order, single or double quotes, optional spaces and a trailing comma, then only
// spaces up to the closing newline. A hand-written scanner (no regex, no recursion: bounded time
// and stack for any input); it refuses everything NumPy refuses and, to stay small, some things
// NumPy accepts (escapes in strings, structured dtypes, numbers with signs, underscores or leading
// zeros).
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace fuzzyq::detail {

// NumPy 1.24 and later refuse headers longer than this without allow_pickle (max_header_size).
inline constexpr std::size_t kMaxNpyHeader = 10000;

struct NpyHeader {
  std::string descr;
  bool fortran_order = false;
  std::vector<std::size_t> shape;
};

// std::invalid_argument saying what is wrong and at which byte of the header.
[[nodiscard]] NpyHeader parse_npy_header(std::string_view header);

}  // namespace fuzzyq::detail
