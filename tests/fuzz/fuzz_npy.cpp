// SPDX-License-Identifier: MIT
// libFuzzer target: the .npy reader, on the bytes of a whole file (header parser, size checks,
// every dtype the tables use). Any input must be read or refused with fuzzyq's error classes.
#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "fuzzyq/errors.hpp"
#include "fuzzyq/npy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("fuzzyq-fuzz-npy-" + std::to_string(::getpid()));
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const fuzzyq::NpyMatrix m = fuzzyq::read_npy(path);
    if (m.data.size() != m.rows * m.cols) __builtin_trap();
  } catch (const fuzzyq::InputError&) {
  } catch (const fuzzyq::IoError&) {
  }
  try {
    (void)fuzzyq::read_npy_vector<std::int64_t>(path);
  } catch (const fuzzyq::InputError&) {
  } catch (const fuzzyq::IoError&) {
  }
  try {
    (void)fuzzyq::read_npy_vector<std::uint8_t>(path);
  } catch (const fuzzyq::InputError&) {
  } catch (const fuzzyq::IoError&) {
  }
  return 0;
}
