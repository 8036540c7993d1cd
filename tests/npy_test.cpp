// SPDX-License-Identifier: MIT
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "fuzzyq/atomic_file.hpp"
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
