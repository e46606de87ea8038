#pragma once
// Wall time per phase of the step (Simulation::enable_phase_timing), and
// the clock a step carries through its phases.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>

namespace bdem {

// Wall time per phase of the step, when enabled (enable_phase_timing).
struct PhaseTimes {
  // breakage: a step's breakages recorded, the removed rows compacted and
  // what the executors derive from the rows rebuilt (incidence, routes,
  // the active contacts), taken out of the phases it runs in.
  enum Phase : std::size_t {
    neighbours, bonds, contacts, boundaries, integrate, observers, breakage, count
  };
  std::array<const char*, count> names{"neighbours", "bonds", "contacts+gather", "boundaries",
                                       "integrate", "observers", "breakage"};
  std::array<double, count> seconds{};
  std::uint64_t steps = 0, rebuilds = 0, exact_skin_checks = 0;
  double total() const {
    double t = 0;
    for (double s : seconds) t += s;
    return t;
  }
};

// Laps of one step into PhaseTimes (nothing when timing is off).
class PhaseClock {
public:
  explicit PhaseClock(PhaseTimes* t = nullptr) : times_(t) {
    if (times_) last_ = std::chrono::steady_clock::now();
  }
  void lap(std::size_t phase) {
    if (!times_) return;
    const auto now = std::chrono::steady_clock::now();
    times_->seconds[phase] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  bool on() const { return times_ != nullptr; }
  // Splits the time since the last lap at `mid` between two phases.
  void split(std::size_t first, std::chrono::steady_clock::time_point mid, std::size_t second) {
    if (!times_) return;
    const auto now = std::chrono::steady_clock::now();
    times_->seconds[first] += std::chrono::duration<double>(mid - last_).count();
    times_->seconds[second] += std::chrono::duration<double>(now - mid).count();
    last_ = now;
  }

private:
  PhaseTimes* times_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace bdem
