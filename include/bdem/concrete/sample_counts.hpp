#pragma once
// The concrete sample of a run in numbers (docs/RUNS.md): particles per
// phase (the end caps' mortar counted as mortar too) and bonds per kind
// (ITZ, MM, cap), printed before a run and kept in its summary.
#include <bdem/concrete.hpp>

#include <cstddef>
#include <cstdio>
#include <vector>

namespace bdem {

struct ConcreteSampleCounts {
  std::size_t aggregate = 0, mortar = 0, caps = 0;  // mortar includes the caps'
  std::size_t bonds_itz = 0, bonds_mm = 0, bonds_cap = 0;
};

// The bonds as they are now (intact ones: after a resume, fewer than at the start).
inline ConcreteSampleCounts count_concrete_sample(const ConcreteSimulation& sim, const EndCaps& caps) {
  std::vector<std::size_t> per_phase(sim.table().phase_count(), 0);
  for (auto ph : sim.particles().phase) ++per_phase[ph];
  std::vector<std::size_t> per_pair(sim.table().pair_count(), 0);
  for (auto k : sim.bonds().pair) ++per_pair[k];
  ConcreteSampleCounts c;
  c.caps = caps.enabled() ? per_phase[concrete_cap_phase] : 0;
  c.aggregate = per_phase[0];
  c.mortar = per_phase[1] + c.caps;
  c.bonds_itz = per_pair[sim.table().pair(0, 1)];
  c.bonds_mm = per_pair[sim.table().pair(1, 1)];
  if (caps.enabled())
    for (PhaseId ph = 0; ph <= concrete_cap_phase; ++ph) c.bonds_cap += per_pair[sim.table().pair(ph, concrete_cap_phase)];
  return c;
}

// "sample: A aggregate + M mortar particles, B bonds (ITZ, MM), H0, A0"
// and the end caps' line; `bonds0`: the bonds created; `restored`: the
// counts are those of a resumed run.
inline void print_concrete_sample(const ConcreteSampleCounts& c, std::size_t bonds0, bool restored, double height0,
                                  double area0, const EndCaps& caps) {
  std::printf("sample: %zu aggregate + %zu mortar particles, %zu bonds (%zu ITZ, %zu MM%s), "
              "H0 %.4g m, A0 %.4g m^2\n",
              c.aggregate, c.mortar, bonds0, c.bonds_itz, c.bonds_mm, restored ? " intact now" : "", height0, area0);
  if (caps.enabled())
    std::printf("end caps: %zu mortar particles within %.3g m of the end faces, %zu cap bonds%s "
                "(strengths x %.3g)\n",
                c.caps, caps.depth, c.bonds_cap, restored ? " intact now" : "", caps.strength_factor);
}

}  // namespace bdem
