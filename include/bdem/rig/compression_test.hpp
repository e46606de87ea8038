#pragma once
// A compression test of a concrete sample, as one reusable piece: the
// bonded sample (Eq. 1) in the rig, run through a protocol while curve rows
// are sampled. The drivers, the calibration and the tests all use it.
#include <bdem/concrete.hpp>
#include <bdem/rig/compression_rig.hpp>
#include <bdem/rig/curve.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <vector>

namespace bdem {

struct CompressionTestSettings {
  double damping = 0.3;          // local (Cundall) damping
  double mass_scaling = 1;       // density factor, reported in every summary
  double strain_rate = 1;        // platen speed / H0 [1/s]
  double reversal_strain = 0;    // strain of the platen's speed ramp at each segment start (RigSettings)
  double time_step_safety = 0.3;
  double time_step_target = 0;   // > 0: per-particle mass scaling to this step [s] (SimulationSettings)
  bool adaptive_time_step = false;   // renew the step estimate as contacts form and bonds break
  std::uint64_t output_every = 100;  // curve row interval [steps]
  // Glued platens (RigSettings): always for a protocol that pulls; glue_ends
  // for one that does not; glue_depth [m], 0: the mean particle radius.
  bool glue_ends = false;
  double glue_depth = 0;
};

struct ConcreteCompressionTest {
  std::unique_ptr<ConcreteSimulation> sim;
  std::unique_ptr<CompressionRig<ConcreteSimulation>> rig;
  std::size_t bonds0 = 0;
};

inline ConcreteCompressionTest make_concrete_test(const Packing<double>& packing,
                                                  const ConcreteParameters& model,
                                                  const Protocol& protocol,
                                                  const CompressionTestSettings& settings) {
  require(settings.output_every >= 1, "output_every", settings.output_every, "must be >= 1");
  SimulationSettings<double> ss;
  ss.local_damping = settings.damping;
  ss.mass_scaling = settings.mass_scaling;
  ss.time_step_safety = settings.time_step_safety;
  ss.time_step_target = settings.time_step_target;
  ss.adaptive_time_step = settings.adaptive_time_step;
  ConcreteCompressionTest t;
  t.sim = std::make_unique<ConcreteSimulation>(concrete_particles(packing, model),
                                               make_concrete_table(model), ss);
  t.bonds0 = t.sim->create_bonds(model.bonding);
  RigSettings<double> rs;
  rs.strain_rate = settings.strain_rate;
  rs.reversal_strain = settings.reversal_strain;
  rs.glue_ends = settings.glue_ends;
  rs.glue_depth = settings.glue_depth;
  if (packing.domain.kind == "cylinder") {
    const double d = packing.domain.get("diameter");
    rs.area = pi<double> * 0.25 * d * d;
  }
  t.rig = std::make_unique<CompressionRig<ConcreteSimulation>>(*t.sim, protocol, rs, model.platen);
  return t;
}

// What run_protocol keeps between steps: the rows so far and the broken-bond
// counter. It is part of a checkpoint, so a stopped run can go on exactly
// where it was (between two steps).
struct ProtocolRun {
  std::vector<CurveRow> rows;
  BrokenBondCounter counter{0};
  bool started = false;

  template <class Archive>
  void checkpoint(Archive& a) {
    a.section("protocol run");
    a(rows);
    a(counter);
    a(started);
  }
};

// The pieces of run_protocol, for drivers that checkpoint between steps:
// protocol_start records the first row (once), protocol_steps steps until
// the protocol ends or *stop (or `on_step` returns false), protocol_finish
// records the last row.
inline void protocol_record(ConcreteCompressionTest& t, ProtocolRun& run,
                            const std::function<void(const CurveRow&)>& on_record) {
  run.rows.push_back(sample_curve(*t.sim, *t.rig, run.counter));
  if (on_record) on_record(run.rows.back());
}
inline void protocol_start(ConcreteCompressionTest& t, ProtocolRun& run,
                           const std::function<void(const CurveRow&)>& on_record = {}) {
  if (run.started) return;
  run.counter = BrokenBondCounter(t.sim->table().pair_count());
  run.started = true;
  protocol_record(t, run, on_record);
}
inline void protocol_steps(ConcreteCompressionTest& t, ProtocolRun& run, std::uint64_t output_every,
                           const std::function<void(const CurveRow&)>& on_record,
                           const std::function<bool()>& on_step,
                           const std::atomic<bool>* stop = nullptr) {
  auto& sim = *t.sim;
  auto& rig = *t.rig;
  auto go_on = [&] { return !rig.finished() && !(stop && *stop); };
  if (!go_on()) return;
  // (one OpenMP region for the steps of a team: Simulation::run_while)
  sim.run_while([&] {
    if (sim.step_count() % output_every == 0 || rig.segment_changed()) protocol_record(t, run, on_record);
    if (on_step && !on_step()) return false;
    return go_on();
  });
}

// Runs the protocol to its end (or until *stop), sampling a curve row every
// `output_every` steps, at every segment change and at the end;
// `on_record` sees each row, `on_step` runs after every step.
inline std::vector<CurveRow> run_protocol(ConcreteCompressionTest& t, std::uint64_t output_every,
                                          const std::function<void(const CurveRow&)>& on_record = {},
                                          const std::function<void()>& on_step = {},
                                          const std::atomic<bool>* stop = nullptr) {
  ProtocolRun run;
  protocol_start(t, run, on_record);
  protocol_steps(t, run, output_every, on_record,
                 [&] {
                   if (on_step) on_step();
                   return true;
                 },
                 stop);
  protocol_record(t, run, on_record);
  return std::move(run.rows);
}

}  // namespace bdem
