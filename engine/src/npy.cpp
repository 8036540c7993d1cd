// SPDX-License-Identifier: MIT
#include "fuzzyq/npy.hpp"

#include <fmt/format.h>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/kernels/huge_pages.hpp"
#include "npy_header.hpp"

namespace fuzzyq {

static_assert(std::endian::native == std::endian::little,
              ".npy files are written as little-endian float64 straight from memory");

namespace {
constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;
}  // namespace

namespace {

// Format 1.0: magic (6) + version (2) + header length (2) + header, padded with spaces and ended
// by a newline so that the data starts on a 64-byte boundary.
std::string npy_prefix(const std::string& descr, const std::string& shape) {
  std::string header =
      fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': {}, }}", descr, shape);
  const std::size_t unpadded = kMagicSize + 4 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  if (header.size() > 65535) throw std::invalid_argument("write_npy: header too long");
  std::string prefix(kMagic, kMagicSize);
  prefix.push_back(1);
  prefix.push_back(0);
  prefix.push_back(static_cast<char>(header.size() & 0xff));
  prefix.push_back(static_cast<char>(header.size() >> 8));
  return prefix + header;
}

void write_npy_raw(const std::filesystem::path& path, const std::string& descr,
                   const std::string& shape, const void* data, std::size_t bytes) {
  const std::string prefix = npy_prefix(descr, shape);
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(prefix.data(), static_cast<std::streamsize>(prefix.size()));
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  });
}

template <class T>
constexpr const char* npy_descr() {
  if constexpr (std::is_same_v<T, double>) return "<f8";
  if constexpr (std::is_same_v<T, float>) return "<f4";
  if constexpr (std::is_same_v<T, std::int32_t>) return "<i4";
  if constexpr (std::is_same_v<T, std::uint64_t>) return "<u8";
  if constexpr (std::is_same_v<T, std::int64_t>) return "<i8";
  if constexpr (std::is_same_v<T, std::uint8_t>) return "|u1";
}

}  // namespace

std::string npy_matrix_prefix(std::size_t rows, std::size_t cols) {
  return npy_prefix("<f8", fmt::format("({}, {})", rows, cols));
}

void write_npy(const std::filesystem::path& path, std::span<const double> data, std::size_t rows,
               std::size_t cols) {
  if (data.size() != rows * cols) {
    throw std::invalid_argument(
        fmt::format("write_npy: {} values do not fill a {} x {} array", data.size(), rows, cols));
  }
  write_npy_raw(path, "<f8", fmt::format("({}, {})", rows, cols), data.data(),
                data.size() * sizeof(double));
}

template <class T>
void write_npy_vector(const std::filesystem::path& path, std::span<const T> data) {
  write_npy_raw(path, npy_descr<T>(), fmt::format("({},)", data.size()), data.data(),
                data.size() * sizeof(T));
}

template void write_npy_vector<double>(const std::filesystem::path&, std::span<const double>);
template void write_npy_vector<float>(const std::filesystem::path&, std::span<const float>);
template void write_npy_vector<std::int32_t>(const std::filesystem::path&,
                                             std::span<const std::int32_t>);
template void write_npy_vector<std::uint64_t>(const std::filesystem::path&,
                                              std::span<const std::uint64_t>);
template void write_npy_vector<std::int64_t>(const std::filesystem::path&,
                                             std::span<const std::int64_t>);
template void write_npy_vector<std::uint8_t>(const std::filesystem::path&,
                                             std::span<const std::uint8_t>);

namespace {

// A parsed .npy file's header: its dtype and its shape.
struct NpyFile {
  std::string descr;
  std::vector<std::size_t> shape;
};

InputError npy_error(const std::filesystem::path& path, const std::string& what) {
  return InputError(fmt::format("'{}' is not a usable .npy file: {}", path.string(), what));
}

// Reads the header and checks that the file holds exactly the bytes its shape needs (so that
// nothing larger than that is ever read: a device or a huge file named as theta is refused before
// any allocation); leaves `in` at the first byte of the data, and `data` empty.
NpyFile parse_npy_header_of(const std::filesystem::path& path, std::string_view descr,
                            std::size_t element_size, std::ifstream& in) {
  const auto fail = [&](const std::string& what) { return npy_error(path, what); };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw IoError(
        fmt::format("cannot open '{}': {}", path.string(),
                    std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
  }
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  if (ec) throw IoError(fmt::format("cannot open '{}': {}", path.string(), ec.message()));
  in.open(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("cannot open '{}' for reading", path.string()));
  char preamble[12] = {};
  in.read(preamble, 10);
  if (in.gcount() != 10 || std::memcmp(preamble, kMagic, kMagicSize) != 0) {
    throw fail("it does not start with the .npy magic string");
  }
  const auto major = static_cast<unsigned char>(preamble[6]);
  const auto minor = static_cast<unsigned char>(preamble[7]);
  if ((major != 1 && major != 2 && major != 3) || minor != 0) {
    throw fail(
        fmt::format("format version {}.{} is not one NumPy writes (1.0, 2.0, 3.0)", major, minor));
  }
  std::size_t header_len = static_cast<unsigned char>(preamble[8]) |
                           (static_cast<std::size_t>(static_cast<unsigned char>(preamble[9])) << 8);
  std::size_t header_start = 10;
  if (major >= 2) {
    in.read(preamble + 10, 2);
    if (in.gcount() != 2) throw fail("truncated header");
    header_len |= (static_cast<std::size_t>(static_cast<unsigned char>(preamble[10])) << 16) |
                  (static_cast<std::size_t>(static_cast<unsigned char>(preamble[11])) << 24);
    header_start = 12;
  }
  if (header_len > detail::kMaxNpyHeader) {
    throw fail(fmt::format("its header has {} bytes, more than the {} NumPy reads", header_len,
                           detail::kMaxNpyHeader));
  }
  if (file_size < header_start + header_len) throw fail("truncated header");
  std::string header(header_len, '\0');
  in.read(header.data(), static_cast<std::streamsize>(header_len));
  if (static_cast<std::size_t>(in.gcount()) != header_len) throw fail("truncated header");
  detail::NpyHeader h;
  try {
    h = detail::parse_npy_header(header);
  } catch (const std::invalid_argument& e) {
    throw fail(e.what());
  }
  if (h.descr != descr) {
    throw fail(fmt::format("dtype '{}' is not the expected '{}'", h.descr, descr));
  }
  if (h.fortran_order) throw fail("the array is in Fortran order; C order is required");
  std::size_t elements = 1;
  for (std::size_t n : h.shape) {
    if (n != 0 && elements > std::numeric_limits<std::size_t>::max() / element_size / n) {
      throw fail("its shape holds more bytes than any file can");
    }
    elements *= n;
  }
  const std::uintmax_t data_bytes = file_size - header_start - header_len;
  if (data_bytes != elements * element_size) {
    throw fail(fmt::format("its shape needs {} bytes of data, the file holds {}",
                           elements * element_size, data_bytes));
  }
  return NpyFile{std::move(h.descr), std::move(h.shape)};
}

// The header's checks, then all of the data, read straight into `data` (no copy in between: a
// theta of the 41 x 41 x 21 x 21 grid is 53 MB, and every copy of it is fresh pages to fault in).
template <class T>
NpyFile parse_npy(const std::filesystem::path& path, std::string_view descr, std::vector<T>& data) {
  std::ifstream in;
  NpyFile f = parse_npy_header_of(path, descr, sizeof(T), in);
  std::size_t elements = 1;
  for (std::size_t n : f.shape) elements *= n;
  kernels::resize_on_huge_pages(data, elements);
  const auto bytes = static_cast<std::streamsize>(elements * sizeof(T));
  in.read(reinterpret_cast<char*>(data.data()), bytes);
  if (in.gcount() != bytes) throw npy_error(path, "truncated data");
  return f;
}

}  // namespace

NpyMatrix read_npy(const std::filesystem::path& path) {
  NpyMatrix m;
  const NpyFile f = parse_npy(path, "<f8", m.data);
  if (f.shape.size() != 2)
    throw npy_error(path, fmt::format("it has {} dimensions, not 2", f.shape.size()));
  m.rows = f.shape[0];
  m.cols = f.shape[1];
  return m;
}

NpyMatrix read_npy_rows(const std::filesystem::path& path, std::size_t rows, std::size_t cols,
                        std::size_t first, std::size_t count) {
  std::ifstream in;
  const NpyFile f = parse_npy_header_of(path, "<f8", sizeof(double), in);
  if (f.shape.size() != 2)
    throw npy_error(path, fmt::format("it has {} dimensions, not 2", f.shape.size()));
  if (f.shape[0] != rows || f.shape[1] != cols) {
    throw InputError(fmt::format("'{}' has shape ({}, {}), the problem needs ({}, {})",
                                 path.string(), f.shape[0], f.shape[1], rows, cols));
  }
  if (first > rows || count > rows - first) {
    throw std::invalid_argument(fmt::format("rows {} to {} of '{}', which has {}", first,
                                            first + count, path.string(), rows));
  }
  NpyMatrix m;
  m.rows = count;
  m.cols = cols;
  m.first_row = first;
  kernels::resize_on_huge_pages(m.data, count * cols);
  in.seekg(static_cast<std::streamoff>(first * cols * sizeof(double)), std::ios::cur);
  const auto bytes = static_cast<std::streamsize>(m.data.size() * sizeof(double));
  in.read(reinterpret_cast<char*>(m.data.data()), bytes);
  if (in.gcount() != bytes) throw npy_error(path, "truncated data");
  return m;
}

void require_finite(const NpyMatrix& m, const std::filesystem::path& path) {
  for (std::size_t k = 0; k < m.data.size(); ++k) {
    if (!std::isfinite(m.data[k])) {
      throw InputError(fmt::format("'{}': entry ({}, {}) is {}", path.string(),
                                   m.first_row + k / m.cols, k % m.cols, m.data[k]));
    }
  }
}

template <class T>
std::vector<T> read_npy_vector(const std::filesystem::path& path) {
  std::vector<T> v;
  const NpyFile f = parse_npy(path, npy_descr<T>(), v);
  if (f.shape.size() != 1)
    throw npy_error(path, fmt::format("it has {} dimensions, not 1", f.shape.size()));
  return v;
}

template std::vector<double> read_npy_vector<double>(const std::filesystem::path&);
template std::vector<float> read_npy_vector<float>(const std::filesystem::path&);
template std::vector<std::int32_t> read_npy_vector<std::int32_t>(const std::filesystem::path&);
template std::vector<std::uint64_t> read_npy_vector<std::uint64_t>(const std::filesystem::path&);
template std::vector<std::int64_t> read_npy_vector<std::int64_t>(const std::filesystem::path&);
template std::vector<std::uint8_t> read_npy_vector<std::uint8_t>(const std::filesystem::path&);

}  // namespace fuzzyq
