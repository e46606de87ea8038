#pragma once
// Stopping a run between two steps (docs/RUNS.md): SIGINT (Ctrl-C) and
// SIGTERM only set a flag; the run's loop sees it after the step, writes
// a checkpoint and its outputs, publishes them and ends (--resume goes on).
#include <atomic>
#include <csignal>

namespace bdem {

// Set by the signal handlers of stop_on_signals(); a run's loop reads it.
inline std::atomic<bool> stop_requested{false};

namespace detail {
extern "C" inline void on_stop_signal(int) { stop_requested = true; }
}  // namespace detail

inline void stop_on_signals() {
  std::signal(SIGINT, detail::on_stop_signal);
  std::signal(SIGTERM, detail::on_stop_signal);
}

}  // namespace bdem
