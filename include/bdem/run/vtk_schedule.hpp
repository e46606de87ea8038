#pragma once
// When and what a run writes for ParaView (docs/RUNS.md): a frame is four
// VTK files, vtk/<k>_<label>_{particles,bonds,broken,contacts}.vtu (the
// particles' damage, the bonds with their crack states, the broken bonds,
// the contacts), listed in series.pvd by time. A compression run writes
// one at the start ("initial"), one each time the envelope strain first
// passes a multiple of eps_c ("eps1.5", ...) and one at the end ("final",
// "interrupted" or "failure").
#include <bdem/io/vtk.hpp>
#include <bdem/rig/crack_history.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace bdem {

// Frames on the envelope at these multiples of the nominal eps_c: due at
// the first step whose strain reaches the multiple while at the envelope
// (the largest strain so far), never on an unloading branch.
struct EnvelopeFrameSchedule {
  std::vector<double> multiples{0.5, 1.0, 1.5, 2.0, 3.0};
  double eps_c = 0.0022;
  double envelope = 0;    // the largest strain so far
  std::uint64_t next = 0;  // the next multiple due

  // After each step: the label of the frame due now ("eps1.5"), or "".
  std::string due(double strain) {
    envelope = std::max(envelope, strain);
    if (next >= multiples.size() || strain < multiples[next] * eps_c || strain < envelope) return {};
    char label[32];
    std::snprintf(label, sizeof label, "eps%.1f", multiples[next]);
    return label;
  }
  // The frame due was written.
  void advance() { ++next; }
};

// The frames written so far (part of a run's checkpoint).
struct VtkFrameList {
  std::uint64_t count = 0;
  std::vector<double> times;
  std::vector<std::string> files;  // the particles file of each, relative to the run's folder

  // The series of these frames, to `path` (series.pvd).
  PvdSeries series(const std::filesystem::path& path) const {
    PvdSeries s(path);
    for (std::size_t k = 0; k < files.size(); ++k) s.add(times[k], files[k]);
    return s;
  }
};

// Writes frame number frames.count, labelled `label`, of a bonded sample
// into `folder`/vtk/, and adds it to `frames` and `series` (the caller
// writes the series). `initial_counts`: the bonds per particle at the
// start (bond_counts), for the damage.
template <class Sim>
void write_bonded_frame(const std::filesystem::path& folder, const Sim& sim, const CrackHistory& cracks,
                        std::span<const Index> initial_counts, std::span<const std::string> pair_names,
                        const std::string& label, VtkFrameList& frames, PvdSeries& series) {
  const std::string stem = "vtk/" + std::to_string(frames.count++) + "_" + label;
  const auto damage = particle_damage(sim.bonds(), initial_counts);
  const auto states = cracks.states_of(sim.bonds());
  write_particles_vtu(folder / (stem + "_particles.vtu"), sim.particles(), std::span<const double>(damage));
  write_bonds_vtu(folder / (stem + "_bonds.vtu"), sim.particles(), sim.bonds(),
                  std::span<const std::uint8_t>(states), pair_names);
  write_broken_bonds_vtu(folder / (stem + "_broken.vtu"), sim.bonds().broken, pair_names);
  write_contacts_vtu(folder / (stem + "_contacts.vtu"), sim.particles(), sim.contacts());
  series.add(sim.time(), stem + "_particles.vtu");
  frames.times.push_back(sim.time());
  frames.files.push_back(stem + "_particles.vtu");
}

}  // namespace bdem
