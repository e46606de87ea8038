#pragma once
// The one-thread force pass: each bond adds its force and torques straight
// into the particle arrays, in bond order, then each active contact does
// the same in candidate order; the boundaries run, and the integrator
// advances every particle. The order of additions the team executors
// reproduce bit for bit.
#include <bdem/parallel/threads.hpp>
#include <bdem/engine/phase_timer.hpp>
#include <bdem/parallel/executor.hpp>

#include <algorithm>
#include <cstddef>

namespace bdem {

template <class Model>
class SerialScatter {
public:
  using S = typename Model::Scalar;

  StepReport<S> step(ForcePassParts<Model>& f, PhaseClock& clock) {
    f.particles.clear_forces();
    const std::size_t nb = f.bonds.size(), bond_blocks = block_count(nb);
    f.bond_pass.partials().resize(2 * bond_blocks);
    f.bond_pass.prepare(f.bonds);
    f.breakage.clear();
    for (std::size_t k = 0; k < bond_blocks; ++k)
      f.template bond_block<BondDelivery::direct>(k * reduction_block,
                                                  std::min(nb, (k + 1) * reduction_block),
                                                  f.bond_pass.partial(k), f.breakage.list());
    f.book_bonds(bond_blocks);
    clock.lap(PhaseTimes::bonds);
    if (!f.breakage.empty()) {
      f.record_breakage();
      f.compact_breakage();
      f.refresh_contacts();  // (the contacts a removed bond freed)
      clock.lap(PhaseTimes::breakage);
    }
    f.refresh_contacts();
    const auto& active = f.contact_pass.active();
    f.template contact_block<true>(active.data(), 0, active.size());
    f.book_contacts();
    clock.lap(PhaseTimes::contacts);
    const BoundaryCalls& b = f.boundaries;
    if (b.runs) {  // (one run: every particle)
      b.prepare_runs(b.engine, 1);
      b.apply_run(b.engine, 0, 0, f.particles.size());
    }
    b.apply(b.engine);
    clock.lap(PhaseTimes::boundaries);
    return Model::Integrator::advance(f.particles, f.dt(), f.integ);
  }
};

}  // namespace bdem
