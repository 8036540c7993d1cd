// SPDX-License-Identifier: MIT
#pragma once

// The stop of a running solve on SIGINT or SIGTERM: the solve stops after the sweep in which the
// signal arrived, writes a last checkpoint (fuzzyq/checkpoint_recorder.hpp) and says how to
// resume; `--resume DIR` continues and ends bitwise where the uninterrupted solve would have.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace fuzzyq::cli {

// A solve stopped by a signal: main() exits with 128 + the signal's number, as shells expect.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
  [[nodiscard]] int signal() const noexcept { return signal_; }

 private:
  int signal_;
};

// The error that ends a solve a signal stopped: `where` says how far each variant got, and the
// message how to resume from `checkpoint` (empty: none was asked for, so nothing was kept).
[[noreturn]] void throw_interrupted(int signal, const std::string& where,
                                    const std::filesystem::path& checkpoint);

// Catches SIGINT and SIGTERM while it lives (the previous handlers come back after); the first
// signal asks the solve to stop after its current sweep, a second one kills as usual.
class SignalStop {
 public:
  SignalStop();
  ~SignalStop();
  SignalStop(const SignalStop&) = delete;
  SignalStop& operator=(const SignalStop&) = delete;
  // The signal received, or 0.
  [[nodiscard]] static int received() noexcept;
};

// The command line as given (for the resume hint), recorded by main().
void set_command_line(int argc, char** argv);
[[nodiscard]] const std::string& command_line();

}  // namespace fuzzyq::cli
