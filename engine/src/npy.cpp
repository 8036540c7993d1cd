// SPDX-License-Identifier: MIT
#include "fuzzyq/npy.hpp"

#include <fmt/format.h>
#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "fuzzyq/atomic_file.hpp"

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
void write_npy_raw(const std::filesystem::path& path, const std::string& descr,
                   const std::string& shape, const void* data, std::size_t bytes) {
  std::string header =
      fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': {}, }}", descr, shape);
  const std::size_t unpadded = kMagicSize + 4 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  if (header.size() > 65535) throw std::invalid_argument("write_npy: header too long");
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(kMagic, kMagicSize);
    const unsigned char version_and_length[4] = {1, 0,
                                                 static_cast<unsigned char>(header.size() & 0xff),
                                                 static_cast<unsigned char>(header.size() >> 8)};
    out.write(reinterpret_cast<const char*>(version_and_length), 4);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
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

// A parsed .npy file: its dtype, its shape, and the raw data bytes.
struct NpyFile {
  std::string descr;
  std::vector<std::size_t> shape;
  std::string bytes;
  std::size_t data_offset = 0;

  [[nodiscard]] std::size_t data_bytes() const { return bytes.size() - data_offset; }
};

std::runtime_error npy_error(const std::filesystem::path& path, const std::string& what) {
  return std::runtime_error(fmt::format("'{}' is not a usable .npy file: {}", path.string(), what));
}

NpyFile parse_npy(const std::filesystem::path& path) {
  const auto fail = [&](const std::string& what) { return npy_error(path, what); };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot open '{}' for reading", path.string()));
  NpyFile f;
  f.bytes.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string& bytes = f.bytes;
  if (bytes.size() < kMagicSize + 4 || bytes.compare(0, kMagicSize, kMagic, kMagicSize) != 0) {
    throw fail("it does not start with the .npy magic string");
  }
  const auto major = static_cast<unsigned char>(bytes[6]);
  std::size_t header_len = 0;
  std::size_t header_start = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(bytes[8]) | (static_cast<unsigned char>(bytes[9]) << 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw fail("truncated header");
    for (int b = 3; b >= 0; --b) {
      header_len = (header_len << 8) | static_cast<unsigned char>(bytes[8 + b]);
    }
    header_start = 12;
  } else {
    throw fail(fmt::format("format version {} is not supported", major));
  }
  if (bytes.size() < header_start + header_len) throw fail("truncated header");
  const std::string header = bytes.substr(header_start, header_len);
  f.data_offset = header_start + header_len;

  std::smatch match;
  if (!std::regex_search(header, match, std::regex(R"('descr'\s*:\s*'([^']*)')"))) {
    throw fail("no 'descr' in the header");
  }
  f.descr = match[1];
  if (!std::regex_search(header, match, std::regex(R"('fortran_order'\s*:\s*(True|False))"))) {
    throw fail("no 'fortran_order' in the header");
  }
  if (match[1] != "False") throw fail("the array is in Fortran order; C order is required");
  if (!std::regex_search(header, match, std::regex(R"('shape'\s*:\s*\(([^)]*)\))"))) {
    throw fail("no 'shape' in the header");
  }
  const std::string shape = match[1];
  const std::regex number(R"(\d+)");
  for (auto it = std::sregex_iterator(shape.begin(), shape.end(), number);
       it != std::sregex_iterator(); ++it) {
    f.shape.push_back(std::stoull(it->str()));
  }
  return f;
}

void check_size(const std::filesystem::path& path, const NpyFile& f, std::size_t elements,
                std::size_t element_size) {
  if (f.data_bytes() != elements * element_size) {
    throw npy_error(path, fmt::format("its shape needs {} bytes of data, the file holds {}",
                                      elements * element_size, f.data_bytes()));
  }
}

}  // namespace

NpyMatrix read_npy(const std::filesystem::path& path) {
  const NpyFile f = parse_npy(path);
  if (f.descr != "<f8") {
    throw npy_error(path, fmt::format("dtype '{}' is not little-endian float64 ('<f8')", f.descr));
  }
  if (f.shape.size() != 2)
    throw npy_error(path, fmt::format("it has {} dimensions, not 2", f.shape.size()));
  NpyMatrix m;
  m.rows = f.shape[0];
  m.cols = f.shape[1];
  check_size(path, f, m.rows * m.cols, sizeof(double));
  m.data.resize(m.rows * m.cols);
  if (!m.data.empty()) std::memcpy(m.data.data(), f.bytes.data() + f.data_offset, f.data_bytes());
  return m;
}

template <class T>
std::vector<T> read_npy_vector(const std::filesystem::path& path) {
  const NpyFile f = parse_npy(path);
  if (f.descr != npy_descr<T>()) {
    throw npy_error(path,
                    fmt::format("dtype '{}' is not the expected '{}'", f.descr, npy_descr<T>()));
  }
  if (f.shape.size() != 1)
    throw npy_error(path, fmt::format("it has {} dimensions, not 1", f.shape.size()));
  check_size(path, f, f.shape[0], sizeof(T));
  std::vector<T> v(f.shape[0]);
  if (!v.empty()) std::memcpy(v.data(), f.bytes.data() + f.data_offset, f.data_bytes());
  return v;
}

template std::vector<double> read_npy_vector<double>(const std::filesystem::path&);
template std::vector<float> read_npy_vector<float>(const std::filesystem::path&);
template std::vector<std::int32_t> read_npy_vector<std::int32_t>(const std::filesystem::path&);
template std::vector<std::uint64_t> read_npy_vector<std::uint64_t>(const std::filesystem::path&);
template std::vector<std::int64_t> read_npy_vector<std::int64_t>(const std::filesystem::path&);
template std::vector<std::uint8_t> read_npy_vector<std::uint8_t>(const std::filesystem::path&);

}  // namespace fuzzyq
