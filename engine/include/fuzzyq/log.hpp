// SPDX-License-Identifier: MIT
#pragma once

// The library's log: one spdlog logger of its own, never spdlog's default one, so that a program
// linking the library decides what is printed and where. By default it writes warnings and errors
// to stderr and nothing to stdout; the compiler's and solver's progress lines are at info and debug
// level. An application that wants them sets the level (fuzzyq::logger()->set_level(...)) or hands
// the library its own logger; the fuzzyq command line hands it its own.
#include <memory>

namespace spdlog {
class logger;
}

namespace fuzzyq {

// The logger the library writes to (thread-safe).
[[nodiscard]] std::shared_ptr<spdlog::logger> logger();
// Makes the library write to `l` from now on; nullptr restores the default (stderr, warnings).
void set_logger(std::shared_ptr<spdlog::logger> l);

}  // namespace fuzzyq
