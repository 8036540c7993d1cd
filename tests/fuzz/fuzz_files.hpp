// SPDX-License-Identifier: MIT
#pragma once

// What the fuzz targets over the library's own directories share: a directory of valid files,
// kept whole, and a copy of it per input in which one file (chosen by the input's first byte) is
// replaced by the rest of the input's bytes, so that libFuzzer mutates arrays and JSON alike.
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fuzzyq::fuzz {

class MutatedDirectory {
 public:
  // `name` names the scratch directories; `make(dir)` writes the valid files into dir.
  template <class Make>
  MutatedDirectory(const std::string& name, const Make& make)
      : valid_(std::filesystem::temp_directory_path() /
               ("fuzzyq-fuzz-" + name + "-" + std::to_string(::getpid()))),
        work_(valid_.string() + "-work") {
    std::filesystem::remove_all(valid_);
    make(valid_);
    for (const auto& e : std::filesystem::directory_iterator(valid_))
      files_.push_back(e.path().filename());
    std::sort(files_.begin(), files_.end());  // so that a seed's first byte names one file
  }

  // The directory of this input: the valid files, with file data[0] % files (in name order)
  // replaced by the rest.
  const std::filesystem::path& with(const std::uint8_t* data, std::size_t size) {
    std::filesystem::remove_all(work_);
    std::filesystem::copy(valid_, work_);
    if (size > 0 && !files_.empty()) {
      std::ofstream out(work_ / files_[data[0] % files_.size()],
                        std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
    }
    return work_;
  }

 private:
  std::filesystem::path valid_, work_;
  std::vector<std::filesystem::path> files_;
};

}  // namespace fuzzyq::fuzz
