// SPDX-License-Identifier: MIT
#include "checkpointer.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <atomic>
#include <cstring>
#include <utility>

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

Checkpointer::Checkpointer(std::filesystem::path dir, double every_seconds, const Problem& problem,
                           const SolverOptions& options, const std::vector<Variant>& variants,
                           const std::vector<SolveStart>& starts, const std::vector<int>& threads)
    : dir_(std::move(dir)),
      every_(every_seconds),
      problem_(problem),
      options_(options),
      order_(variants),
      last_write_(std::chrono::steady_clock::now()) {
  for (std::size_t k = 0; k < variants.size(); ++k) {
    Variant_& v = state_[variants[k]];
    v.threads = threads[k];
    if (k < starts.size()) {
      v.deltas = starts[k].deltas;
      v.snapshot = starts[k];
    }
  }
}

IterationObserver Checkpointer::observe(IterationObserver inner) {
  return [this, inner = std::move(inner)](const IterationReport& r) {
    const int signal = SignalStop::received();
    {
      const std::lock_guard lock(mutex_);
      Variant_& v = state_.at(r.variant);
      v.deltas.push_back(r.delta);
      const bool last = signal != 0 || r.iteration >= r.max_iterations || r.delta <= r.target_delta;
      const auto now = std::chrono::steady_clock::now();
      const bool due = std::chrono::duration<double>(now - last_write_).count() >= every_;
      if (!dir_.empty() && (last || due)) {
        v.snapshot = SolveStart{r.theta(), r.iteration, v.deltas};
        if (due && signal == 0) {
          write_locked();
          last_write_ = now;
        }
      }
    }
    const ObserverAction action = inner ? inner(r) : ObserverAction::proceed;
    return signal != 0 ? ObserverAction::stop : action;
  };
}

void Checkpointer::write_locked() {
  std::vector<CheckpointEntry> entries;
  for (Variant v : order_) entries.push_back({v, state_.at(v).threads, state_.at(v).snapshot});
  write_checkpoint(dir_, problem_, options_, entries);
  spdlog::debug("checkpoint written to {}", dir_.string());
}

void Checkpointer::finish() {
  const std::lock_guard lock(mutex_);
  if (!dir_.empty()) write_locked();
}

void Checkpointer::interrupted(int signal) {
  std::string where;
  {
    const std::lock_guard lock(mutex_);
    for (Variant v : order_) {
      where += fmt::format("{}{} after sweep {}", where.empty() ? "" : ", ", to_string(v),
                           state_.at(v).deltas.size());
    }
    if (!dir_.empty()) write_locked();
  }
  throw_interrupted(signal, where, dir_);
}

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
