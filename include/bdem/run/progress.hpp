#pragma once
// The progress line of a protocol run, with its ETA (docs/RUNS.md):
//
//   step 141824  segment 8/11  strain 3.656e-03  stress   2.70 MPa  broken 4585  KE/E 1.5e-02  70.4 %  ETA 56 s
//
// rewritten in place (carriage return) at most every 2 s, the clock read
// every 256 steps. The fraction done counts the protocol's segments
// equally, each by its own progress; the ETA assumes the rest goes at the
// pace so far.
#include <bdem/rig/compression_rig.hpp>
#include <bdem/rig/compression_test.hpp>
#include <bdem/rig/protocol.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <vector>

namespace bdem {

// Fraction of the protocol done, in [0, 1].
inline double protocol_progress(const Protocol& p, std::size_t segment, double strain, double stress,
                                double segment_start_strain, double segment_start_stress) {
  if (segment >= p.segments.size()) return 1.0;
  const auto& s = p.segments[segment];
  double f = 0;
  if (s.kind == SegmentKind::load_to_strain)
    f = (strain - segment_start_strain) / std::max(1e-30, s.target - segment_start_strain);
  else if (s.kind == SegmentKind::unload_to_stress)
    f = (segment_start_stress - stress) / std::max(1e-30, segment_start_stress - s.target);
  else if (s.kind == SegmentKind::pull_to_strain)
    f = (segment_start_strain - strain) / std::max(1e-30, s.target + segment_start_strain);
  return (double(segment) + std::clamp(f, 0.0, 1.0)) / double(p.segments.size());
}

class ProgressLine {
public:
  using Clock = std::chrono::steady_clock;

  // `start`: where the elapsed time (and so the ETA) counts from.
  template <class Sim>
  explicit ProgressLine(const CompressionRig<Sim>& rig, Clock::time_point start = Clock::now())
      : start_(start), last_print_(Clock::now()), segment_(rig.segment()), segment_strain_(rig.strain()),
        segment_stress_(rig.stress()) {}

  // After every step; `quasi_static`: the last curve row's kinetic /
  // elastic energy ratio.
  template <class Sim>
  void step(const Sim& sim, const CompressionRig<Sim>& rig, double quasi_static) {
    if (rig.segment_changed()) {
      segment_ = rig.segment();
      segment_strain_ = rig.strain();
      segment_stress_ = rig.stress();
    }
    if ((sim.step_count() & 255) != 0) return;
    const auto now = Clock::now();
    if (now - last_print_ < std::chrono::seconds(2)) return;
    last_print_ = now;
    const double f = protocol_progress(rig.protocol(), segment_, rig.strain(), rig.stress(), segment_strain_,
                                       segment_stress_);
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = f > 1e-6 ? elapsed * (1 - f) / f : 0;
    std::printf("\rstep %llu  segment %zu/%zu  strain %.3e  stress %6.2f MPa  broken %zu  "
                "KE/E %.1e  %4.1f %%  ETA %.0f s   ",
                (unsigned long long)sim.step_count(), segment_ + 1, rig.protocol().segments.size(),
                rig.strain(), rig.stress() / 1e6, sim.bonds().broken.size(), quasi_static, 100 * f, eta);
    std::fflush(stdout);
  }

  // Ends the line.
  static void finish() { std::printf("\n"); }

private:
  Clock::time_point start_, last_print_;
  std::size_t segment_;
  double segment_strain_, segment_stress_;
};

// run_protocol (rig/compression_test.hpp) with the progress line, until
// the protocol ends or *stop (no checkpoints: calibration runs).
inline std::vector<CurveRow> run_protocol_with_progress(
    ConcreteCompressionTest& t, std::uint64_t output_every,
    const std::function<void(const CurveRow&)>& on_record = {}, const std::function<void()>& on_step = {},
    const std::atomic<bool>* stop = nullptr) {
  ProgressLine progress(*t.rig);
  double last_quasi_static = 0;
  auto record = [&](const CurveRow& row) {
    last_quasi_static = row.quasi_static;
    if (on_record) on_record(row);
  };
  auto step = [&] {
    if (on_step) on_step();
    progress.step(*t.sim, *t.rig, last_quasi_static);
  };
  auto rows = run_protocol(t, output_every, record, step, stop);
  ProgressLine::finish();
  return rows;
}

}  // namespace bdem
