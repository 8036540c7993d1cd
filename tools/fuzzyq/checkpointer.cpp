// SPDX-License-Identifier: MIT
#include "checkpointer.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <atomic>
#include <cstring>

namespace fuzzyq::cli {

namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the handler may only touch a lock-free flag");

extern "C" void on_signal(int s) { g_signal.store(s); }

struct sigaction g_previous_int {
}, g_previous_term{};

std::string g_command_line;

}  // namespace

SignalStop::SignalStop() {
  g_signal.store(0);
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // a second signal takes the default action: it kills
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
}

SignalStop::~SignalStop() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

int SignalStop::received() noexcept { return g_signal.load(); }

void throw_interrupted(int signal, const std::string& where,
                       const std::filesystem::path& checkpoint) {
  const std::string name = signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal";
  if (checkpoint.empty()) {
    throw Interrupted(signal, fmt::format("stopped by {} ({}); no --checkpoint was asked for, so "
                                          "nothing was kept",
                                          name, where));
  }
  const std::string& cmd = command_line();
  const std::string again = cmd.find("--resume") != std::string::npos
                                ? cmd
                                : fmt::format("{} --resume {}", cmd, checkpoint.string());
  throw Interrupted(signal, fmt::format("stopped by {} ({}); checkpoint written to '{}'. Resume "
                                        "with:\n  {}",
                                        name, where, checkpoint.string(), again));
}

void set_command_line(int argc, char** argv) {
  g_command_line.clear();
  for (int k = 0; k < argc; ++k) {
    const std::string a = argv[k];
    const bool plain = !a.empty() && a.find_first_of(" \t'\"$\\`!*?;&|<>()") == std::string::npos;
    if (!g_command_line.empty()) g_command_line += ' ';
    if (plain) {
      g_command_line += a;
    } else {
      std::string quoted = "'";
      for (char c : a) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
      g_command_line += quoted + "'";
    }
  }
}

const std::string& command_line() { return g_command_line; }

}  // namespace fuzzyq::cli
