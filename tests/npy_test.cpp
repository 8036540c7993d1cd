// SPDX-License-Identifier: MIT
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "fuzzyq/atomic_file.hpp"
#include "fuzzyq/errors.hpp"
#include "fuzzyq/npy.hpp"

namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "fuzzyq-npy-test";
  fs::create_directories(dir);
  return dir / name;
}
}  // namespace

TEST_CASE(".npy round-trips bitwise", "[io]") {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> d;
  std::vector<double> v(7 * 3);
  for (double& x : v) x = d(rng);
  v[4] = -0.0;
  const auto path = scratch("round.npy");
  fuzzyq::write_npy(path, v, 7, 3);
  const auto m = fuzzyq::read_npy(path);
  CHECK(m.rows == 7);
  CHECK(m.cols == 3);
  CHECK(std::memcmp(m.data.data(), v.data(), v.size() * sizeof(double)) == 0);
  // Format 1.0 with the data on a 64-byte boundary.
  CHECK((fs::file_size(path) - v.size() * 8) % 64 == 0);
}

TEST_CASE("bad .npy files are refused with the reason", "[io]") {
  using Catch::Matchers::Contains;
  const auto path = scratch("bad.npy");
  const auto write = [&](const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
  };
  write("hello");
  CHECK_THROWS_WITH(fuzzyq::read_npy(path), Contains("magic"));
  fuzzyq::write_npy(path, std::vector<double>(6, 1.0), 2, 3);
  fs::resize_file(path, fs::file_size(path) - 8);
  CHECK_THROWS_WITH(fuzzyq::read_npy(path), Contains("needs 48 bytes of data, the file holds 40"));
  CHECK_THROWS_WITH(fuzzyq::read_npy(scratch("missing.npy")), Contains("cannot open"));
}

TEST_CASE("a failed atomic write leaves neither the file nor a temporary", "[io]") {
  const auto path = scratch("atomic.txt");
  fs::remove(path);
  CHECK_THROWS(fuzzyq::write_file_atomically(path, [](std::ostream& out) {
    out << "partial";
    throw std::runtime_error("disk full");
  }));
  CHECK_FALSE(fs::exists(path));
  for (const auto& entry : fs::directory_iterator(path.parent_path())) {
    CHECK(entry.path().filename().string().find("atomic.txt.tmp") == std::string::npos);
  }
}

TEST_CASE("an atomic write never replaces what is not a regular file", "[io]") {
  using Catch::Matchers::Contains;
  const auto write = [](const std::filesystem::path& p) {
    fuzzyq::write_file_atomically(p, [](std::ostream& out) { out << "data"; });
  };
  // /dev/null stays a device, and a directory stays a directory.
  CHECK_THROWS_WITH(write("/dev/null"),
                    Contains("'/dev/null': it exists and is not a regular file"));
  CHECK(std::filesystem::is_character_file("/dev/null"));
  const auto dir = std::filesystem::temp_directory_path() / "fuzzyq-atomic-dir";
  std::filesystem::create_directories(dir);
  CHECK_THROWS_WITH(write(dir), Contains("is not a regular file"));
  CHECK(std::filesystem::is_directory(dir));
}

TEST_CASE("a directory is replaced as a whole, or not at all", "[io][artifact]") {
  using Catch::Matchers::Contains;
  const fs::path parent = scratch("replace");
  fs::remove_all(parent);
  fs::create_directories(parent);
  const fs::path dir = parent / "out";
  const auto ours = [](const fs::path& d) { return fs::exists(d / "marker"); };
  const auto write = [](const fs::path& d, const std::string& name) {
    std::ofstream(d / "marker") << "m";
    std::ofstream(d / name) << name;
  };
  const auto names = [&] {
    std::set<std::string> n;
    for (const auto& e : fs::directory_iterator(parent)) n.insert(e.path().filename().string());
    return n;
  };
  fuzzyq::replace_directory(dir, ours, [&](const fs::path& d) { write(d, "old"); });
  fuzzyq::replace_directory(dir, ours, [&](const fs::path& d) { write(d, "new"); });
  // The new contents only (no file of the old survives), and no temporary beside it.
  CHECK(fs::exists(dir / "new"));
  CHECK_FALSE(fs::exists(dir / "old"));
  CHECK(names() == std::set<std::string>{"out"});
  // A failing fill leaves the old directory as it was, and no temporary.
  CHECK_THROWS_WITH(fuzzyq::replace_directory(dir, ours,
                                              [&](const fs::path& d) {
                                                write(d, "half");
                                                throw std::runtime_error("disk full");
                                              }),
                    Contains("disk full"));
  CHECK(fs::exists(dir / "new"));
  CHECK_FALSE(fs::exists(dir / "half"));
  CHECK(names() == std::set<std::string>{"out"});
  // A temporary of a process that is gone (a killed run) is cleaned up by the next replacement;
  // pid 2^22 + 1 is above Linux's pid limit, so it never runs.
  fs::create_directories(parent / ".out.fuzzyq-tmp.4194305.0");
  fuzzyq::replace_directory(dir, ours, [&](const fs::path& d) { write(d, "third"); });
  CHECK(names() == std::set<std::string>{"out"});
  // A directory that is not a previous output is never replaced.
  const fs::path mine = parent / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "thesis.tex") << "years of work";
  CHECK_THROWS_WITH(fuzzyq::replace_directory(mine, ours, [&](const fs::path&) {}),
                    Contains("not a previous output"));
  CHECK(fs::exists(mine / "thesis.tex"));
}

namespace {
// A .npy file with the given header text (padded to a 64-byte boundary and ended by a newline, as
// NumPy writes it) followed by `data_bytes` zero bytes.
void write_with_header(const fs::path& path, std::string header, std::size_t data_bytes,
                       bool pad = true) {
  if (pad) {
    header.append((64 - (10 + header.size() + 1) % 64) % 64, ' ');
    header.push_back('\n');
  }
  std::string bytes = "\x93NUMPY";
  bytes += std::string{'\x01', '\x00'};
  bytes.push_back(static_cast<char>(header.size() & 0xff));
  bytes.push_back(static_cast<char>((header.size() >> 8) & 0xff));
  bytes += header;
  bytes.append(data_bytes, '\0');
  std::ofstream(path, std::ios::binary) << bytes;
}
}  // namespace

TEST_CASE("the .npy header is parsed strictly: what NumPy writes passes, what it refuses fails",
          "[io][npy]") {
  using Catch::Matchers::Contains;
  const auto path = scratch("header.npy");
  // Accepted: NumPy's own spellings.
  for (const std::string header :
       {"{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }",
        "{\"descr\": \"<f8\", \"fortran_order\": False, \"shape\": (2, 3)}",
        "{'shape': (2,3,), 'fortran_order': False, 'descr': '<f8'}"}) {
    INFO(header);
    write_with_header(path, header, 48);
    const auto m = fuzzyq::read_npy(path);
    CHECK(m.rows == 2);
    CHECK(m.cols == 3);
  }
  // Refused, with the reason.
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (-2, 3), }", "non-negative integer"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), 'x': 1}", "unknown key 'x'"},
      {"{'descr': '<f8', 'fortran_order': False}", "lacks 'shape'"},
      {"{'descr': '<f8', 'descr': '<f8', 'fortran_order': False, 'shape': (2, 3)}", "twice"},
      {"{'descr': '<f8', 'fortran_order': 0, 'shape': (2, 3)}", "True or False"},
      {"{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3)}", "Fortran order"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (6)}", "not a tuple"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (02, 3)}", "leading zero"},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3)}", "dtype '<f4'"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3)} junk", "after the header"},
      {"{'descr': '<f8\\n', 'fortran_order': False, 'shape': (2, 3)}", "plain printable"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999, 3)}", "too large"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (4294967296, 4294967296, 4294967296)}",
       "more bytes than any file"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3)", "expected '}'"},
  };
  for (const auto& [header, why] : bad) {
    INFO(header);
    write_with_header(path, header, 48);
    CHECK_THROWS_WITH(fuzzyq::read_npy(path), Contains(why));
  }
  // A header of 40,000 spaces (a regex parser recursed until the stack ran out) is refused by size.
  write_with_header(path,
                    "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }" +
                        std::string(40000, ' ') + "\n",
                    48, false);
  CHECK_THROWS_WITH(fuzzyq::read_npy(path), Contains("more than the 10000 NumPy reads"));
  // Not a regular file: refused before anything is read.
  CHECK_THROWS_WITH(fuzzyq::read_npy("/dev/zero"), Contains("not a regular file"));
  CHECK_THROWS_WITH(fuzzyq::read_npy(fs::temp_directory_path()), Contains("not a regular file"));
}

TEST_CASE("mutated .npy files are read back exactly or refused, never anything else", "[io][npy]") {
  const auto path = scratch("mutated.npy");
  const std::vector<double> v = {1.5, -2.0, 3.25, 4.0, 5.5, 6.75};
  fuzzyq::write_npy(path, v, 2, 3);
  std::ifstream in(path, std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::mt19937_64 rng(90);
  int refused = 0, read = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string bytes = good;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % 128 < 120 ? rng() % 128 : rng() % bytes.size();
      switch (rng() % 3) {
        case 0:
          bytes[at % bytes.size()] = static_cast<char>(rng() % 256);
          break;
        case 1:
          bytes.erase(at % bytes.size(), 1);
          break;
        default:
          bytes.insert(at % (bytes.size() + 1), 1, static_cast<char>(rng() % 256));
      }
    }
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    try {
      const auto m = fuzzyq::read_npy(path);
      ++read;
      CHECK(m.data.size() == m.rows * m.cols);  // whatever shape it claims, it holds
    } catch (const std::exception& e) {         // fuzzyq::InputError, or IoError
      ++refused;
      CHECK(std::string(e.what()).find("mutated.npy") != std::string::npos);
    }
  }
  CHECK(refused > 2000);  // most mutations break the file
  CHECK(read + refused == 3000);
}

TEST_CASE("rows of a .npy file read alone are those of the whole", "[io]") {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> d;
  const std::size_t rows = 13, cols = 4;
  std::vector<double> v(rows * cols);
  for (double& x : v) x = d(rng);
  const auto path = scratch("rows.npy");
  fuzzyq::write_npy(path, v, rows, cols);
  for (std::size_t first = 0; first <= rows; ++first) {
    for (std::size_t count = 0; first + count <= rows; ++count) {
      const fuzzyq::NpyMatrix m = fuzzyq::read_npy_rows(path, rows, cols, first, count);
      REQUIRE(m.rows == count);
      REQUIRE(m.cols == cols);
      REQUIRE(m.first_row == first);
      REQUIRE(std::equal(m.data.begin(), m.data.end(), v.begin() + first * cols));
    }
  }
  // Another shape than the caller's is an input error naming both; rows past the end are refused.
  REQUIRE_THROWS_AS(fuzzyq::read_npy_rows(path, rows + 1, cols, 0, 1), fuzzyq::InputError);
  REQUIRE_THROWS_WITH(fuzzyq::read_npy_rows(path, rows + 1, cols, 0, 1),
                      Catch::Matchers::Contains("has shape (13, 4), the problem needs (14, 4)"));
  REQUIRE_THROWS_AS(fuzzyq::read_npy_rows(path, rows, cols, 10, 4), std::invalid_argument);
  // A NaN in the rows read is named by its row in the file.
  v[9 * cols + 2] = std::nan("");
  fuzzyq::write_npy(path, v, rows, cols);
  const fuzzyq::NpyMatrix m = fuzzyq::read_npy_rows(path, rows, cols, 8, 3);
  REQUIRE_THROWS_AS(fuzzyq::require_finite(m, path), fuzzyq::InputError);
  REQUIRE_THROWS_WITH(fuzzyq::require_finite(m, path),
                      Catch::Matchers::Contains("entry (9, 2) is nan"));
}
