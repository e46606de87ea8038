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
  double time_step_safety = 0.3;
  std::uint64_t output_every = 100;  // curve row interval [steps]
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
  ConcreteCompressionTest t;
  t.sim = std::make_unique<ConcreteSimulation>(concrete_particles(packing, model),
                                               make_concrete_table(model), ss);
  t.bonds0 = t.sim->create_bonds(model.bonding);
  RigSettings<double> rs;
  rs.strain_rate = settings.strain_rate;
  if (packing.domain.kind == "cylinder") {
    const double d = packing.domain.get("diameter");
    rs.area = pi<double> * 0.25 * d * d;
  }
  t.rig = std::make_unique<CompressionRig<ConcreteSimulation>>(*t.sim, protocol, rs, model.platen);
  return t;
}

// Runs the protocol to its end (or until *stop), sampling a curve row every
// `output_every` steps, at every segment change and at the end;
// `on_record` sees each row, `on_step` runs after every step.
inline std::vector<CurveRow> run_protocol(ConcreteCompressionTest& t, std::uint64_t output_every,
                                          const std::function<void(const CurveRow&)>& on_record = {},
                                          const std::function<void()>& on_step = {},
                                          const std::atomic<bool>* stop = nullptr) {
  auto& sim = *t.sim;
  auto& rig = *t.rig;
  BrokenBondCounter counter(sim.table().pair_count());
  std::vector<CurveRow> rows;
  auto record = [&] {
    rows.push_back(sample_curve(sim, rig, counter));
    if (on_record) on_record(rows.back());
  };
  record();
  while (!rig.finished() && !(stop && *stop)) {
    sim.step();
    if (sim.step_count() % output_every == 0 || rig.segment_changed()) record();
    if (on_step) on_step();
  }
  record();
  return rows;
}

}  // namespace bdem
