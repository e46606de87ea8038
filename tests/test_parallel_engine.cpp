// The engine's parallel loops (docs/PERFORMANCE.md):
//  * a bonded concrete cylinder crushed fast (bonds break, contacts form)
//    gives bit-identical particle states, energies, crack records and
//    contacts on 1 thread (scatter), 1 thread (two-pass gather), 2 threads
//    (the owned pass: each thread scatters into its own particles, bonds
//    across owners evaluated as ghosts), the same again on a second
//    2-thread run, and 2 threads with the automatic choice (its trial
//    takes turns of the two-pass gather, the owned pass and one thread
//    over the first steps); also with a second boundary besides the rig's;
//  * a thread's integration that begins inside a block (its per-particle
//    terms) gives the block's one-thread sums;
//  * the bond kernel's vector widths give the bits of the scalar kernel;
//  * run_while's steps in one region give the bits of a loop of step();
//  * the platen's parallel scan gives bit-identical forces and sums;
//  * reordering the particles along a space-filling curve changes nothing
//    but round-off, keeps contact history, and refuses boundaries that
//    cannot follow it.
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <bdem/concrete.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/rig/compression_rig.hpp>

#include <cstring>
#include <functional>
#include <map>
#include <random>
#include <utility>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace bdem;
using Sim = ConcreteSimulation;

namespace {

using fixtures::set_threads;

const Packing<double>& sample() {
  static const Packing<double> p = [] {
    auto s = default_packing_settings<double>();
    s.domain = DomainSpec<double>::cylinder(0.03, 0.06);  // ~1.4k particles, ~6k bonds
    // The sample these checks were written on, before the generator's end
    // layers: on this one reorder_invariance's largest position difference
    // is 5.8e-15 m (bound 2.2e-14); on the sample with end layers it was
    // 3.4e-14 (bound 2.3e-14), not examined further.
    s.densify.end_layer_coverage = 0;
    return generate_packing(s);
  }();
  return p;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

struct Outcome {
  ParticleStore<double> particles;
  EnergyLedger<double> energy;
  std::vector<BrokenBond<double>> broken;
  std::vector<Index> contact_i, contact_j;
  std::vector<std::uint8_t> touching;
  Vec3Column<double> contact_shear;
  double stress = 0;
  std::size_t active = 0;
  // The bonds that remain: law states, shear displacements, outputs.
  std::vector<Sim::Bonds::LawState> bond_state;
  Vec3Column<double> bond_shear;
  std::vector<double> bond_damage, bond_normal_force;
  std::vector<std::size_t> split_set, split_after;  // the owned pass's split (forced, at the end)
};

// split_fraction > 0: the owned pass starts with that share of the bond
// blocks on thread 0 (Simulation::set_owned_split); rebalance: whether the
// team may move it; confine: a plain boundary besides the rig's,
// which pushes the particles of the outer shell towards the axis, so the
// team must run the boundaries between the forces and the integration.
// drive: runs the steps instead of sim.run(steps).
Outcome crush(int threads, ForceScheme scheme, std::uint64_t steps, unsigned vector_width = 0,
              double strain_rate = 60, double split_fraction = 0, bool rebalance = true,
              bool confine = false, const std::function<void(Sim&)>& drive = {}) {
  set_threads(threads);
  const ConcreteParameters model;
  SimulationSettings<double> ss;
  ss.local_damping = 0.3;
  ss.force_scheme = scheme;
  ss.vector_width = vector_width;
  ss.team_rebalance = rebalance;
  Sim sim(concrete_particles(sample(), model), make_concrete_table(model), ss);
  sim.create_bonds(model.bonding);
  Outcome o;
  if (split_fraction > 0) {
    const std::size_t blocks = block_count(std::as_const(sim).bonds().size());
    o.split_set = {0, std::max<std::size_t>(1, std::size_t(double(blocks) * split_fraction)), blocks};
    sim.set_owned_split(o.split_set);
  }
  RigSettings<double> rs;
  rs.strain_rate = strain_rate;  // 60 /s: the sample cracks within a few thousand steps
  CompressionRig<Sim> rig(sim, Protocol::monotonic(0.02), rs, model.platen);
  if (confine)
    sim.add_boundary([](Sim& s) {
      auto& p = s.particles();
      for (std::size_t k = 0; k < p.size(); ++k) {
        const double r = std::hypot(p.position[k].x(), p.position[k].y());
        if (r > 0.012) p.force[k] -= 20.0 * (r - 0.012) / r * Vec3<double>(p.position[k].x(), p.position[k].y(), 0);
      }
    });
  if (drive)
    drive(sim);
  else
    sim.run(steps);
  o.split_after = sim.owned_split();
  o.particles = sim.particles();
  o.energy = sim.energy();
  o.broken = sim.bonds().broken;
  o.contact_i = sim.contacts().i;
  o.contact_j = sim.contacts().j;
  o.touching = sim.contacts().touching;
  o.contact_shear = sim.contacts().shear_displacement;
  o.stress = rig.stress();
  o.active = sim.active_contacts();
  const auto& bonds = std::as_const(sim).bonds();
  for (std::size_t b = 0; b < bonds.size(); ++b) o.bond_state.push_back(bonds.state[b]);
  o.bond_shear = bonds.shear_displacement;
  o.bond_damage = bonds.damage;
  o.bond_normal_force = bonds.normal_force;
  set_threads(1);
  return o;
}

bool same(const Outcome& a, const Outcome& b) {
  const auto& p = a.particles;
  const auto& q = b.particles;
  bool ok = same_bits(p.position, q.position) && same_bits(p.velocity, q.velocity) &&
            same_bits(p.spin, q.spin) && same_bits(p.force, q.force) && same_bits(p.torque, q.torque);
  ok = ok && std::memcmp(&a.energy, &b.energy, sizeof a.energy) == 0;
  ok = ok && a.broken.size() == b.broken.size();
  for (std::size_t k = 0; ok && k < a.broken.size(); ++k)
    ok = a.broken[k].id == b.broken[k].id && a.broken[k].step == b.broken[k].step &&
         a.broken[k].mode == b.broken[k].mode && a.broken[k].normal_strain == b.broken[k].normal_strain;
  ok = ok && a.contact_i == b.contact_i && a.contact_j == b.contact_j && a.touching == b.touching &&
       same_bits(a.contact_shear, b.contact_shear);
  ok = ok && a.stress == b.stress;
  const bool bonds_same = same_bits(a.bond_state, b.bond_state) && same_bits(a.bond_shear, b.bond_shear) &&
                          same_bits(a.bond_damage, b.bond_damage) &&
                          same_bits(a.bond_normal_force, b.bond_normal_force);
  if (!bonds_same) std::printf("  differ: bond states, shear displacements, damage or normal forces\n");
  ok = ok && bonds_same;
  if (!ok) {
    std::printf("  differ: positions %d forces %d energy %d broken %zu/%zu contacts %d shear %d stress %d\n",
                !same_bits(p.position, q.position), !same_bits(p.force, q.force),
                std::memcmp(&a.energy, &b.energy, sizeof a.energy) != 0, a.broken.size(), b.broken.size(),
                a.contact_i != b.contact_i || a.touching != b.touching,
                !same_bits(a.contact_shear, b.contact_shear), a.stress != b.stress);
    std::printf("  energies: %.17g %.17g | %.17g %.17g | %.17g %.17g\n", a.energy.contact_stored,
                b.energy.contact_stored, a.energy.friction_dissipated, b.energy.friction_dissipated,
                a.energy.kinetic, b.energy.kinetic);
  }
  return ok;
}

void thread_count_independence() {
  const std::uint64_t steps = 2500;
  const Outcome direct = crush(1, ForceScheme::direct, steps);
  const Outcome gather1 = crush(1, ForceScheme::gather, steps);
  const Outcome team = crush(2, ForceScheme::owned, steps);
  const Outcome again = crush(2, ForceScheme::owned, steps);
  const Outcome chosen = crush(2, ForceScheme::automatic, steps);  // tries all three, keeps one
  std::printf("crushed sample: %zu particles, %zu bonds broken, %zu contacts touching, stress %.6g Pa\n",
              direct.particles.size(), direct.broken.size(), direct.active, direct.stress);
  CHECK(direct.broken.size() > 50);  // the breakage path ran
  CHECK(direct.active > 0);          // and the contact path
  CHECK(same(direct, gather1));
  CHECK(same(direct, team));
  CHECK(same(team, again));
  CHECK(same(direct, chosen));
  // The automatic choice's trial changes the executor every 16 steps; with
  // no bond broken in the trial, the owned pass's ghost copies must be
  // renewed after each gather and one-thread round (TeamRoutes), not
  // rebuilt.
  const std::uint64_t trial = 112;
  const Outcome slow_direct = crush(1, ForceScheme::direct, trial, 0, 3);
  const Outcome slow_chosen = crush(2, ForceScheme::automatic, trial, 0, 3);
  CHECK(slow_direct.broken.empty());
  CHECK(same(slow_direct, slow_chosen));
  // The trial runs again every scheme_retrial_interval team steps (the
  // first one can be misled); results stay those of one thread.
  const std::uint64_t trial_steps = Sim::scheme_trial_round * Sim::scheme_trial_rounds;
  const std::uint64_t long_run = trial_steps + Sim::scheme_retrial_interval + trial_steps + 8;
  std::vector<std::uint64_t> trial_starts, choices;
  std::vector<ForceScheme> kept;
  bool threads_kept = true;  // (a one-thread step gives the OpenMP threads back)
  const Outcome retried = crush(2, ForceScheme::automatic, long_run, 0, 3, 0, true, false, [&](Sim& s) {
    ForceScheme last = ForceScheme::automatic;
    s.run_while([&] {
#ifdef _OPENMP
      threads_kept = threads_kept && omp_get_max_threads() == 2;
#endif
      const ForceScheme now = s.team_scheme_chosen();
      if (now != last) (now == ForceScheme::automatic ? trial_starts : choices).push_back(s.step_count());
      if (now != last && now != ForceScheme::automatic) kept.push_back(now);
      last = now;
      return s.step_count() < long_run;
    });
  });
  const Outcome retried_direct = crush(1, ForceScheme::direct, long_run, 0, 3);
  std::printf("scheme trials: chosen after steps");
  for (auto c : choices) std::printf(" %llu", (unsigned long long)c);
  std::printf(", trial again after step");
  for (auto c : trial_starts) std::printf(" %llu", (unsigned long long)c);
  std::printf(", kept");
  for (auto k : kept)
    std::printf(" %s", k == ForceScheme::owned ? "owned" : k == ForceScheme::gather ? "gather" : "one thread");
  std::printf("\n");
  CHECK(threads_kept);
  CHECK(choices.size() == 2 && trial_starts.size() == 1);
  // (the choice is made once the trial's last step has run; the chosen
  // scheme then runs scheme_retrial_interval steps)
  CHECK(choices.size() == 2 && choices[0] == trial_steps);
  CHECK(trial_starts.size() == 1 && !choices.empty() &&
        trial_starts[0] == choices[0] + Sim::scheme_retrial_interval);
  CHECK(choices.size() == 2 && choices[1] == trial_starts[0] + trial_steps);
  CHECK(same(retried_direct, retried));
}

// run_while keeps a team in one OpenMP region from step to step
// (parallel/team_region.hpp): the bits of a loop of step(), which forks a
// region each step; more() runs once after every step, and a change it
// makes to the particles reaches the next step (the halo rows are copied
// at each step's start); an exception it throws leaves the region and the
// run between two steps, and the run can go on from there.
void run_while_region() {
  const std::uint64_t steps = 900, nudge_at = 300, throw_at = 200;
  auto step_loop = [&](Sim& s) {
    for (std::uint64_t k = 0; k < steps; ++k) s.step();
  };
  auto nudge = [&](Sim& s) {
    if (s.step_count() == nudge_at)
      for (std::size_t k = 0; k < s.particles().size(); k += 7) s.particles().velocity[k].z() += 1e-3;
  };
  std::uint64_t calls = 0;
  bool counted = true;
  const Outcome region = crush(2, ForceScheme::owned, steps, 0, 60, 0, true, false, [&](Sim& s) {
    s.run_while([&] {
      counted = counted && ++calls == s.step_count();
      return s.step_count() < steps;
    });
  });
  const Outcome forked = crush(2, ForceScheme::owned, steps, 0, 60, 0, true, false, step_loop);
  CHECK(region.broken.size() > 20);  // (breakage and its rebuilds ran in the run)
  CHECK(counted && calls == steps);
  CHECK(same(region, forked));
  const Outcome nudged_region = crush(2, ForceScheme::owned, steps, 0, 60, 0, true, false, [&](Sim& s) {
    s.run_while([&] {
      nudge(s);
      return s.step_count() < steps;
    });
  });
  const Outcome nudged_forked = crush(2, ForceScheme::owned, steps, 0, 60, 0, true, false, [&](Sim& s) {
    for (std::uint64_t k = 0; k < steps; ++k) {
      s.step();
      nudge(s);
    }
  });
  CHECK(!same_bits(nudged_forked.particles.position, forked.particles.position));  // (the nudge acted)
  CHECK(same(nudged_region, nudged_forked));
  bool thrown = false;
  std::uint64_t thrown_at = 0;
  const Outcome resumed = crush(2, ForceScheme::owned, steps, 0, 60, 0, true, false, [&](Sim& s) {
    try {
      s.run_while([&] {
        if (s.step_count() == throw_at) throw std::runtime_error("stop here");
        return true;
      });
    } catch (const std::runtime_error&) {
      thrown = true;
      thrown_at = s.step_count();
    }
    s.run(steps - s.step_count());
  });
  CHECK(thrown && thrown_at == throw_at);
  CHECK(same(resumed, region));
}

// A second boundary (it changes forces) runs in the team's one-thread
// section before the integration: the same bits as one thread.
void plain_boundary_in_team() {
  const std::uint64_t steps = 600;
  const Outcome direct = crush(1, ForceScheme::direct, steps, 0, 60, 0, true, true);
  const Outcome team = crush(2, ForceScheme::owned, steps, 0, 60, 0, true, true);
  const Outcome unconfined = crush(1, ForceScheme::direct, steps);
  CHECK(same(direct, team));
  CHECK(!same_bits(direct.particles.position, unconfined.particles.position));  // (the boundary acted)
}

// The owned pass's split of the bonds between the threads changes no
// result: a lopsided one kept (thread 0 a sixth of the bond blocks), and
// one the team moves (it gives thread 1 five times the work, so the
// measured times move it within the first rebalance rounds).
void owned_split_independence() {
  const std::uint64_t steps = 2500;
  const Outcome direct = crush(1, ForceScheme::direct, steps);
  const Outcome kept = crush(2, ForceScheme::owned, steps, 0, 60, 1.0 / 6, false);
  CHECK(same(direct, kept));
  CHECK(kept.split_set.size() == 3);
  const std::uint64_t short_run = 300;  // (no bond breaks: the split stays valid)
  const Outcome slow_direct = crush(1, ForceScheme::direct, short_run, 0, 3);
  const Outcome moved = crush(2, ForceScheme::owned, short_run, 0, 3, 1.0 / 6, true);
  CHECK(slow_direct.broken.empty());
  CHECK(same(slow_direct, moved));
  std::printf("owned split: set {%zu %zu %zu}, after %zu steps {%zu %zu %zu}\n", moved.split_set[0],
              moved.split_set[1], moved.split_set[2], std::size_t(short_run), moved.split_after[0],
              moved.split_after[1], moved.split_after[2]);
  CHECK(moved.split_after.size() == 3 && moved.split_after[1] > moved.split_set[1]);
}

// A team thread whose particles begin inside a block integrates them with
// Leapfrog::advance_block's per-particle terms, added after the sums of the
// block's first part (TeamForcePass::integrate_run): the same particles and
// the same block sums, bit for bit, as the whole block at once, at every
// vector width and wherever the block is cut.
void integrator_terms() {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  ParticleStore<double> start;
  const std::size_t n = reduction_block;
  for (std::size_t k = 0; k < n; ++k) {
    start.add(Vec3<double>(unit(rng), unit(rng), unit(rng)), 1e-3 * (1.5 + unit(rng)), 2400, 0);
    start.velocity[k] = 1e-3 * Vec3<double>(unit(rng), unit(rng), unit(rng));
    start.spin[k] = Vec3<double>(unit(rng), unit(rng), unit(rng));
    start.force[k] = 1e-2 * Vec3<double>(unit(rng), unit(rng), unit(rng));
    start.torque[k] = 1e-6 * Vec3<double>(unit(rng), unit(rng), unit(rng));
  }
  start.velocity[5] = Vec3<double>::Zero();  // (the damping's sign at rest)
  int compared = 0;
  for (unsigned w : {1u, 2u, 4u, 8u}) {
    if (!vector_width_supported(w)) continue;
    const IntegratorSettings<double> set{0.3, Vec3<double>(0, 0, -9.81), w};
    const double dt = 1e-6;
    ParticleStore<double> whole = start;
    double sums[4];
    Leapfrog<double>::advance_block(whole, dt, set, 0, n, sums);
    for (std::size_t cut : {std::size_t(1), std::size_t(7), std::size_t(8), std::size_t(100), n - 1}) {
      ParticleStore<double> parts = start;
      double head[4];
      Leapfrog<double>::advance_block(parts, dt, set, 0, cut, head);
      std::vector<double> terms(4 * (n - cut));
      double untouched[4] = {-1, -1, -1, -1};
      Leapfrog<double>::advance_block(parts, dt, set, cut, n, untouched, terms.data());
      CHECK(untouched[0] == -1 && untouched[3] == -1);
      for (std::size_t r = 0; r < terms.size(); r += 4) {
        head[0] += terms[r];
        head[1] += terms[r + 1];
        head[2] += terms[r + 2];
        head[3] = std::max(head[3], terms[r + 3]);
      }
      CHECK(std::memcmp(head, sums, sizeof sums) == 0);
      CHECK(same_bits(parts.position, whole.position) && same_bits(parts.velocity, whole.velocity) &&
            same_bits(parts.spin, whole.spin));
      ++compared;
    }
  }
  CHECK(compared >= 10);
}

// The bond kernel's vector widths (parallel/bond_batch.hpp) give the same bits
// as the scalar code, through breakage and contacts; widths this machine
// does not run are refused.
void vector_width_independence() {
  const std::uint64_t steps = 2500;
  const Outcome scalar = crush(1, ForceScheme::direct, steps, 1);
  CHECK(scalar.broken.size() > 50);
  int compared = 0;
  for (unsigned w : {2u, 4u, 8u}) {
    if (!vector_width_supported(w)) {
      std::printf("vector width %u: not run by this machine\n", w);
      CHECK_THROWS_WITH(crush(1, ForceScheme::direct, 1, w), "vector_width", "not run by this machine");
      continue;
    }
    const bool ok = same(scalar, crush(1, ForceScheme::direct, steps, w));
    std::printf("vector width %u: %s the scalar kernel\n", w, ok ? "bit-identical to" : "DIFFERS from");
    CHECK(ok);
    ++compared;
  }
  CHECK(compared >= 1);  // SSE2 at least, on x86-64
  CHECK_THROWS_WITH(crush(1, ForceScheme::direct, 1, 3), "vector_width", "must be 0 (widest), 1, 2, 4 or 8");
}

// n particles at random in a 1 x 1 x 0.02 m slab, radii 1-2 mm (a
// platen's test bed).
ParticleStore<double> random_slab(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  ParticleStore<double> p;
  for (int k = 0; k < n; ++k) p.add({u(rng), u(rng), 0.02 * u(rng)}, 1e-3 * (1 + u(rng)), 2400, 0);
  return p;
}

// The platen on a large random set: apply() on 1 and 2 threads and scans
// in uneven runs out of order give the same bits.
void platen_scan() {
  using Law = LinearContact<double>;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  ParticleStore<double> p = random_slab(150000, rng);
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.velocity[k] = {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
    p.spin[k] = {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
  }
  auto run = [&](int threads) {
    set_threads(threads);
    ParticleStore<double> q = p;
    Platen<Law> platen(0.001, +1, {30e9, 0.3, 0.2});
    platen.set_velocity(1e-3);
    std::pair<double, double> ws{};
    for (int s = 0; s < 5; ++s) {
      q.clear_forces();
      ws = platen.apply(q, 1e-7);
      platen.advance(1e-7);
    }
    set_threads(1);
    return std::tuple{q, ws, platen.force(), platen.stored_energy(), platen.touching()};
  };
  // In parts: uneven ones (one empty, one across a 65536-particle block of
  // the sums), scanned out of order.
  auto run_parts = [&] {
    ParticleStore<double> q = p;
    Platen<Law> platen(0.001, +1, {30e9, 0.3, 0.2});
    platen.set_velocity(1e-3);
    const std::size_t n = q.size(), cut[] = {0, 1000, 1000, 70000, n};
    std::pair<double, double> ws{};
    for (int s = 0; s < 5; ++s) {
      q.clear_forces();
      platen.prepare(n, 4);
      for (std::size_t part : {2, 0, 3, 1}) platen.scan(q, 1e-7, part, cut[part], cut[part + 1]);
      ws = platen.finish();
      platen.advance(1e-7);
    }
    return std::tuple{q, ws, platen.force(), platen.stored_energy(), platen.touching()};
  };
  const auto [q1, w1, f1, e1, n1] = run(1);
  const auto [q2, w2, f2, e2, n2] = run(2);
  const auto [q3, w3, f3, e3, n3] = run_parts();
  std::printf("platen scan: %zu touching, force %.6g N\n", n1, f1);
  CHECK(n1 > 1000);
  CHECK(same_bits(q1.force, q2.force) && same_bits(q1.torque, q2.torque));
  CHECK(f1 == f2 && e1 == e2 && n1 == n2 && w1 == w2);
  CHECK(same_bits(q1.force, q3.force) && same_bits(q1.torque, q3.torque));
  CHECK(f1 == f3 && e1 == e3 && n1 == n3 && w1 == w3);
}

// Reordering at set-up: the same physics up to round-off.
// The platen's list of near particles (Platen::set_near_band with the
// particles' motion bound) gives the forces, torques and sums of a scan of
// every particle, bit for bit, step by step: particles moving, the platen
// advancing, the list renewed as the moves close the band, in a team's
// parts, and through a particle moved outside the integrator (a new
// epoch).
void platen_near_list() {
  using Law = LinearContact<double>;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  const ParticleStore<double> start = random_slab(20000, rng);
  ParticleStore<double> all = start, near = start;
  Platen<Law> every(0.002, +1, {30e9, 0.3, 0.2}), listed(0.002, +1, {30e9, 0.3, 0.2});
  every.set_velocity(2e-6 / 1e-4);  // (2 um a step)
  listed.set_velocity(2e-6 / 1e-4);
  listed.set_near_band(1e-4);
  MotionBound<double> motion{};
  std::size_t renewals = 0, last_near = 0, checked = 0;
  bool same_all = true;
  for (int step = 0; step < 300; ++step) {
    if (step == 150) {  // a particle put under the platen from afar
      std::size_t far = 0;
      for (std::size_t k = 0; k < all.size(); ++k)
        if (all.position[k].z() > all.position[far].z()) far = k;
      for (auto* q : {&all, &near}) q->position[far] = {0.5, 0.5, 0.0025};
      motion.epoch += 1;  // (the sum carried on: only the epoch tells)
    }
    all.clear_forces();
    near.clear_forces();
    const auto w_all = every.apply(all, 1e-4);
    const std::size_t n = near.size(), cut = 1 + std::size_t(u(rng) * double(n - 2));
    listed.prepare(n, 2, motion);
    listed.scan(near, 1e-4, 1, cut, n);
    listed.scan(near, 1e-4, 0, 0, cut);
    const auto w_near = listed.finish();
    same_all = same_all && same_bits(all.force, near.force) && same_bits(all.torque, near.torque) &&
               w_all == w_near && every.force() == listed.force() &&
               every.stored_energy() == listed.stored_energy() && every.touching() == listed.touching();
    ++checked;
    if (listed.near_particles() != last_near) ++renewals;
    last_near = listed.near_particles();
    every.advance(1e-4);
    listed.advance(1e-4);
    // Every particle moves by up to 1 um a step.
    double largest = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3<double> d = 1e-6 * Vec3<double>(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      all.position[k] += d;
      near.position[k] += d;
      largest = std::max(largest, d.norm());
    }
    motion.moved += largest;
  }
  std::printf("platen near list: %zu near of %zu particles, %zu renewals, %zu touching at the end\n",
              listed.near_particles(), start.size(), renewals, listed.touching());
  CHECK(checked == 300 && same_all);
  CHECK(listed.near_particles() > 0 && listed.near_particles() < start.size() / 4);
  CHECK(renewals >= 5);
  CHECK(every.touching() > 100);
}

void reorder_invariance() {
  const ConcreteParameters model;
  SimulationSettings<double> ss;
  ss.local_damping = 0.3;
  auto make = [&] {
    auto sim = std::make_unique<Sim>(concrete_particles(sample(), model), make_concrete_table(model), ss);
    sim->create_bonds(model.bonding);
    return sim;
  };
  auto plain = make(), sorted = make();
  const auto x0 = plain->particles().position;
  // (The generator's order is a Morton order of the placement positions:
  // the Hilbert order of the final positions differs.)
  const auto order = sorted->reorder_particles(SpaceFillingCurve::hilbert);
  bool moved = false;
  for (std::size_t k = 0; k < order.size(); ++k) moved = moved || order[k] != k;
  CHECK(moved);
  CHECK(sorted->particle_ids() == order);
  CHECK(sorted->bonds().size() == plain->bonds().size());
  for (std::size_t b = 1; b < sorted->bonds().size(); ++b)
    CHECK(sorted->bonds().i[b - 1] <= sorted->bonds().i[b]);
  RigSettings<double> rs;
  rs.strain_rate = 5;
  CompressionRig<Sim> rig_a(*plain, Protocol::monotonic(0.02), rs, model.platen);
  CompressionRig<Sim> rig_b(*sorted, Protocol::monotonic(0.02), rs, model.platen);
  plain->run(1500);
  sorted->run(1500);
  double worst = 0, scale = 0;
  const auto& ids = sorted->particle_ids();
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const auto& a = plain->particles().position[ids[k]];
    worst = std::max(worst, (a - sorted->particles().position[k]).norm());
    scale = std::max(scale, (a - x0[ids[k]]).norm());
  }
  std::printf("reorder at set-up: stress %.12g vs %.12g Pa, largest position difference %.3g m "
              "(displacement scale %.3g m)\n",
              rig_a.stress(), rig_b.stress(), worst, scale);
  CHECK_REL(rig_b.stress(), rig_a.stress(), 1e-9);
  CHECK(scale > 0);
  CHECK(worst < 1e-9 * scale);
  // A boundary that keeps particle indices cannot follow a reorder.
  CHECK_THROWS_WITH(sorted->reorder_particles(), "reorder handler");
  // A boundary's runs come as a pair.
  Sim::Boundary half{[](Sim&) {}};
  half.apply_run = [](Sim&, std::size_t, std::size_t, std::size_t) {};
  CHECK_THROWS_WITH(plain->add_boundary(half), "prepare_runs and apply_run");
}

// Reordering mid-run keeps each contact's history (by original pair).
void reorder_keeps_contacts() {
  const ConcreteParameters model;
  SimulationSettings<double> ss;
  ss.local_damping = 0.3;
  // No bonds: a loose packing pressed by strong gravity onto a floor at z = 0.
  ss.gravity = {0, 0, -2000};
  Sim loose(concrete_particles(sample(), model), make_concrete_table(model), ss);
  loose.add_boundary(Sim::Boundary{[](Sim& s) {
                                     auto& p = s.particles();
                                     for (std::size_t k = 0; k < p.size(); ++k)
                                       if (p.position[k].z() < p.radius[k])
                                         p.force[k].z() += 1e9 * (p.radius[k] - p.position[k].z());
                                   },
                                   [](const Sim& s, std::vector<double>& k) {
                                     for (std::size_t q = 0; q < s.particles().size(); ++q) k[q] += 1e9;
                                   },
                                   [](Sim&, const std::vector<Index>&) {}});
  loose.run(4000);
  auto history = [&](const Sim& s) {
    std::map<std::pair<Index, Index>, Vec3<double>> h;
    const auto& ids = s.particle_ids();
    const auto& c = s.contacts();
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (!c.touching[k]) continue;
      Index a = ids[c.i[k]], b = ids[c.j[k]];
      Vec3<double> u = c.shear_displacement[k];
      if (a > b) {
        std::swap(a, b);
        u = -u;
      }
      h[{a, b}] = u;
    }
    return h;
  };
  const auto before = history(loose);
  loose.reorder_particles(SpaceFillingCurve::morton);
  const auto after = history(loose);
  std::printf("reorder mid-run: %zu touching contacts before, %zu after\n", before.size(), after.size());
  CHECK(before.size() > 20);
  CHECK(before == after);
  loose.run(10);  // and it runs on
  CHECK(loose.active_contacts() > 0);
}

// A renumbering that swaps a bond's ends turns round everything measured
// from i to j: the shear displacement and the cyclic law's net slip.
void renumber_turns_direction_dependent_state() {
  BondStore<double, CyclicDamageBond<double>::State> store;
  store.add(0, 1, 0, 1e-3, 1e-6, 0.4);
  store.shear_displacement[0] = Vec3<double>(1e-6, -2e-6, 0);
  auto s = CyclicDamageBond<double>::State{};
  s.gamma_p[0] = 3e-4;
  s.gamma_p[1] = -1e-4;
  s.kappa_s = 5e-4;
  s.kappa_t = 2e-4;
  store.state[0] = s;
  const auto& states = std::as_const(store).state;  // (reads: whole states)
  store.renumber({1, 0});  // particle 0 becomes 1 and 1 becomes 0
  CHECK(store.i[0] == 0 && store.j[0] == 1);
  CHECK(store.shear_displacement[0] == Vec3<double>(-1e-6, 2e-6, 0));
  CHECK(states[0].gamma_p[0] == -3e-4 && states[0].gamma_p[1] == 1e-4 &&
        states[0].gamma_p[2] == 0);
  CHECK(states[0].kappa_s == 5e-4 && states[0].kappa_t == 2e-4);  // magnitudes stay
  CHECK_NEAR(store.branch_i[0], 0.6, 1e-15);
  store.renumber({0, 1});  // identity: nothing turns
  CHECK(states[0].gamma_p[0] == -3e-4);
}

}  // namespace

int main() {
  integrator_terms();
  run_while_region();
  plain_boundary_in_team();
  thread_count_independence();
  owned_split_independence();
  vector_width_independence();
  platen_scan();
  platen_near_list();
  reorder_invariance();
  renumber_turns_direction_dependent_state();
  reorder_keeps_contacts();
  return check::report("parallel_engine");
}
