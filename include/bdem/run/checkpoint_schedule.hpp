#pragma once
// When a run writes its checkpoints (docs/RELIABILITY.md, "When
// checkpoints are written"): every `every_steps` steps (0: not by steps)
// and every `minutes` of wall time (0: not by time; the clock is read every
// 64 steps). A stopped run and a guard trip write one too (the run's loop).
#include <chrono>
#include <cstdint>

namespace bdem {

class CheckpointSchedule {
public:
  CheckpointSchedule(std::uint64_t every_steps, double minutes)
      : every_(every_steps), minutes_(minutes), last_(std::chrono::steady_clock::now()) {}

  // After step `step`: is a checkpoint due?
  bool due(std::uint64_t step) const {
    if (every_ > 0 && step % every_ == 0) return true;
    return minutes_ > 0 && (step & 63) == 0 &&
           std::chrono::steady_clock::now() - last_ >= std::chrono::duration<double>(60 * minutes_);
  }
  // A checkpoint was written: the time-based one counts from now.
  void written() { last_ = std::chrono::steady_clock::now(); }

private:
  std::uint64_t every_;
  double minutes_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace bdem
