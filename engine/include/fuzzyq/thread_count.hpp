// SPDX-License-Identifier: MIT
#pragma once

// How many threads a request runs on, decided here for the command line and Python alike.
#include <memory>
#include <string_view>

namespace fuzzyq {

// The threads to use for `requested`: more than the cores is clamped to them with a warning naming
// `name` (the flag or keyword), since every result is the same and more only slows the work down;
// except when `blocks` (block Gauss-Seidel: its result depends on the number of blocks), which
// keeps the request and warns that it oversubscribes. 0 stays 0 (all cores); a value out of range
// is left to the solver's check.
[[nodiscard]] int usable_threads(int requested, bool blocks, std::string_view name = "--threads");

// oneTBB runs no more threads than cores, whatever an arena asks, unless its process-wide cap is
// raised: held for the duration of a command or a call, this raises the cap to `threads` (nothing
// when it is 0 or within the cap already), so that N threads run (and are recorded) even above the
// cores, and oneTBB prints no "number of workers is currently limited" warning on its own.
class ThreadCap {
 public:
  explicit ThreadCap(int threads);
  ~ThreadCap();
  ThreadCap(const ThreadCap&) = delete;
  ThreadCap& operator=(const ThreadCap&) = delete;

 private:
  struct Control;
  std::unique_ptr<Control> control_;
};

}  // namespace fuzzyq
