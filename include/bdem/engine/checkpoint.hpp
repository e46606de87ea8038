#pragma once
// The engine's part of a checkpoint (io/checkpoint.hpp): the signature a
// file must match to be restored into a Simulation, and the checks of the
// restored stores against each other. Each part writes its own fields
// through its checkpoint(Archive&) member; Simulation::checkpoint lists
// them in a fixed order.
#include <bdem/core/contacts.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/engine/settings.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <typeinfo>
#include <vector>

namespace bdem {

// What must be the same as in the stored run: the model's type, the sizes
// of its numbers and states, the sample's size, the phase pairs and the
// settings that change the dynamics (the skin, chosen from the sample at
// construction, is restored).
template <class Model, class Archive, class S>
void checkpoint_signature(Archive& ar, SimulationSettings<S>& settings, std::size_t particles,
                          std::size_t pair_count) {
  ar.expect(std::string(typeid(Model).name()), "model type");
  ar.expect(std::uint32_t(sizeof(S)), "scalar size in bytes");
  ar.expect(std::uint32_t(sizeof(typename Model::BondLaw::State)), "bond law state size in bytes");
  ar.expect(std::uint64_t(particles), "particle count");
  ar.expect(std::uint64_t(pair_count), "phase pair count");
  ar.expect(settings.local_damping, "local_damping");
  ar.expect(settings.time_step_safety, "time_step_safety");
  ar.expect(settings.mass_scaling, "mass_scaling");
  ar.expect(settings.time_step_target, "time_step_target");
  ar.expect(settings.adaptive_time_step, "adaptive_time_step");
  ar(settings.verlet_skin);
}

// Whether restored stores fit together: the particle columns (and the
// particles' start numbers) of one length, every bond's and candidate's
// particles among them and every bond's phase pair in the table (the
// bond store checks its own columns).
template <class S, class Bonds>
bool restored_stores_agree(const ParticleStore<S>& P, const std::vector<Index>& particle_ids,
                           const Bonds& B, const ContactStore<S>& C, std::size_t pair_count) {
  const std::size_t n = P.size(), nc = C.size();
  bool ok = P.position.size() == n && P.velocity.size() == n && P.spin.size() == n &&
            P.force.size() == n && P.torque.size() == n && P.mass.size() == n &&
            P.inertia.size() == n && P.phase.size() == n && particle_ids.size() == n;
  ok = ok && C.j.size() == nc && C.shear_displacement.size() == nc && C.touching.size() == nc &&
       C.bonded.size() == nc && C.normal_force.size() == nc;
  for (std::size_t b = 0; ok && b < B.size(); ++b)
    ok = B.i[b] < n && B.j[b] < n && B.pair[b] < pair_count;
  for (std::size_t c = 0; ok && c < nc; ++c) ok = C.i[c] < n && C.j[c] < n;
  return ok;
}

}  // namespace bdem
