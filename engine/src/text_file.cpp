// SPDX-License-Identifier: MIT
#include "fuzzyq/text_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "fuzzyq/errors.hpp"

namespace fuzzyq {

std::string read_text_file(const std::filesystem::path& path, std::uintmax_t max_bytes,
                           std::string_view what) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw IoError(fmt::format("cannot open {} '{}': it does not exist", what, path.string()));
  // Checked before opening: opening a FIFO for reading blocks until a writer comes.
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(fmt::format("{} '{}' is not a regular file (a device, a directory or a pipe)",
                                 what, path.string()));
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_bytes) {
    throw InputError(fmt::format("{} '{}' is {} bytes, more than the {} a {} may have", what,
                                 path.string(), size, max_bytes, what));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw IoError(
        fmt::format("cannot open {} '{}': {}", what, path.string(), std::strerror(errno)));
  }
  std::string text(static_cast<std::size_t>(ec ? max_bytes : std::min(size, max_bytes)) + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw IoError(fmt::format("cannot read {} '{}'", what, path.string()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > max_bytes) {  // it grew while being read
    throw InputError(fmt::format("{} '{}' is more than the {} bytes a {} may have", what,
                                 path.string(), max_bytes, what));
  }
  return text;
}

}  // namespace fuzzyq
