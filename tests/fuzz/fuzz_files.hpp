// SPDX-License-Identifier: MIT
#pragma once

// What the fuzz targets over the library's own directories share: a directory of valid files,
// kept in memory, and a directory per input holding them with one file (chosen by the input's
// first byte) replaced by the rest of the input's bytes, so that libFuzzer mutates arrays and JSON
// alike.
//
// The per-input directory is written from memory with plain stream writes, never with
// std::filesystem::copy: libFuzzer's -timeout alarm (SIGALRM, installed without SA_RESTART)
// interrupts the sendfile that copy uses, and libstdc++ does not retry it, so a copy fails now
// and then with "Interrupted system call"; the streams retry an interrupted write.
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace fuzzyq::fuzz {

class MutatedDirectory {
 public:
  // `name` names the scratch directory; `make(dir)` writes the valid files into dir.
  template <class Make>
  MutatedDirectory(const std::string& name, const Make& make)
      : work_(std::filesystem::temp_directory_path() /
              ("fuzzyq-fuzz-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(work_);
    make(work_);
    for (const auto& e : std::filesystem::directory_iterator(work_)) {
      std::ifstream in(e.path(), std::ios::binary);
      files_.emplace_back(e.path().filename(), std::string(std::istreambuf_iterator<char>(in), {}));
      if (!in && !in.eof()) fail("cannot read", e.path());
    }
    // so that a seed's first byte names the same file on every run
    std::sort(files_.begin(), files_.end());
  }

  ~MutatedDirectory() {
    std::error_code ec;  // at exit: nothing to report it to
    std::filesystem::remove_all(work_, ec);
  }
  MutatedDirectory(const MutatedDirectory&) = delete;
  MutatedDirectory& operator=(const MutatedDirectory&) = delete;

  // The directory of this input: the valid files, with file data[0] % files (in name order)
  // replaced by the rest.
  const std::filesystem::path& with(const std::uint8_t* data, std::size_t size) {
    std::filesystem::remove_all(work_);  // whatever the last input left, extra files included
    std::filesystem::create_directory(work_);
    const std::size_t replaced =
        size > 0 && !files_.empty() ? data[0] % files_.size() : files_.size();
    for (std::size_t i = 0; i < files_.size(); ++i) {
      const auto& [file, bytes] = files_[i];
      std::ofstream out(work_ / file, std::ios::binary | std::ios::trunc);
      if (i == replaced)
        out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
      else
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      if (!out.flush()) fail("cannot write", work_ / file);
    }
    return work_;
  }

 private:
  // The harness's own failure, not a finding in the library: say so and stop the run.
  [[noreturn]] static void fail(const char* what, const std::filesystem::path& p) {
    std::fprintf(stderr, "fuzz harness: %s %s\n", what, p.c_str());
    std::abort();
  }

  std::filesystem::path work_;
  std::vector<std::pair<std::filesystem::path, std::string>> files_;
};

}  // namespace fuzzyq::fuzz
