// bench_step --force-breaks (benchmarks/forced_breaks.hpp): a primed bond
// breaks in the law's next evaluation, and priming bonds during a run keeps
// the engine's results independent of the thread count: the owned team's
// ghost copies of bonds are not renewed by the priming, so the picks must
// avoid them (if the owned pass's routes change, this test says so).
#include "../benchmarks/forced_breaks.hpp"
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <bdem/concrete.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/rig/compression_rig.hpp>

#include <cstring>
#include <unordered_set>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace bdem;
using Sim = ConcreteSimulation;
using Law = CyclicDamageBond<double>;

namespace {

using fixtures::set_threads;

// The law alone: after exhaust_shear_cohesion, the next evaluation breaks
// the bond in shear (a crack face when the law keeps them), whatever the
// strain and the softening shape.
void primed_law_breaks() {
  for (auto shape : {SofteningShape::linear, SofteningShape::exponential})
    for (bool faces : {false, true})
      for (double strain : {-1e-4, 0.0, 2e-5}) {
        Law::Params p;
        p.softening = shape;
        p.crack_faces = faces;
        p.tension_residual_opening = 0.2;
        Law::State s;
        BondStrain<double> e{strain, Vec3<double>(1e-5, 0, 0)};
        (void)Law::respond(p, s, e);  // (some history first)
        CHECK(bench::exhaust_shear_cohesion<double>(p, s));
        BondStrain<double> next{strain, Vec3<double>(1e-5, 0, 0)};
        const BondStress<double> out = Law::respond(p, s, next);
        CHECK(out.failure == BondFailure::shear);
        CHECK(out.crack_face == faces);
        CHECK((s.faces != 0) == faces);
        if (faces) CHECK(!bench::exhaust_shear_cohesion<double>(p, s));  // (a crack face is not primed again)
      }
}

const Packing<double>& sample() {
  static const Packing<double> p = [] {
    auto s = default_packing_settings<double>();
    s.domain = DomainSpec<double>::cylinder(0.03, 0.06);  // ~1.4k particles, ~6k bonds
    return generate_packing(s);
  }();
  return p;
}

struct Run {
  std::vector<Vec3<double>> position;
  std::size_t rows = 0, broken = 0, primed = 0, broke_when_primed = 0;
  std::size_t split = 0;  // (entries of the owned split at the end: threads + 1 when it ran)
};

// `units` times: `count` bonds primed, then two steps, on `threads`
// threads (a team: the owned pass), the sample loaded by the rig's platens
// (unloaded, its bonds carry nothing and a stale ghost would change no
// bit); the primed bonds that broke in the step they were primed for.
// The picks go to `picks`, or with `replay` are taken from it.
using Picks = std::vector<std::vector<Index>>;
Run primed_run(int threads, bool crack_faces, int units, std::size_t count, Picks& picks,
               bool replay) {
  ConcreteParameters model;
  model.bonding.gamma = 0.5;
  for (auto* b : {&model.mortar, &model.itz}) {
    b->softening = SofteningShape::exponential;
    b->crack_faces = crack_faces;
  }
  SimulationSettings<double> ss;
  ss.local_damping = 0.3;
  ss.force_scheme = ForceScheme::owned;
  Sim sim(concrete_particles(sample(), model), make_concrete_table(model), ss);
  sim.create_bonds(model.bonding);
  sim.reorder_particles();
  RigSettings<double> rs;
  rs.strain_rate = 4;
  const double d = sample().domain.get("diameter");
  rs.area = pi<double> * 0.25 * d * d;
  CompressionRig<Sim> rig(sim, Protocol::monotonic(0.01), rs, model.platen);
  set_threads(threads);
  sim.run(300);
  bench::ForcedBreaks<Sim> picker(11);
  Run r;
  for (int u = 0; u < units; ++u) {
    std::vector<Index> ids;
    if (replay) {
      ids = picks[std::size_t(u)];
      auto& B = const_cast<Sim::Bonds&>(std::as_const(sim).bonds());
      for (Index id : ids)
        for (std::size_t b = 0; b < B.size(); ++b)
          if (B.id[b] == id)
            CHECK(with_state(B.state, b, [&](Law::State& s) {
              return bench::exhaust_shear_cohesion<double>(sim.table().bond(B.pair[b]), s);
            }));
    } else {
      ids = picker.prime(sim, count, threads);
      picks.push_back(ids);
    }
    const std::unordered_set<Index> primed(ids.begin(), ids.end());
    const auto& B = std::as_const(sim).bonds();
    const std::size_t before = B.broken.size();
    const std::uint64_t step = sim.step_count();
    sim.run(2);
    for (std::size_t k = before; k < B.broken.size(); ++k)
      r.broke_when_primed += B.broken[k].step == step && primed.count(B.broken[k].id);
    r.primed += ids.size();
  }
  r.position.assign(sim.particles().position.begin(), sim.particles().position.end());
  r.rows = sim.bonds().size();
  r.broken = sim.bonds().broken.size();
  r.split = sim.owned_split().size();
  return r;
}

void thread_count_independence() {
  for (bool faces : {true, false}) {
    // (the one-thread run primes the team's picks: those the team can take)
    Picks picks;
    const Run team = primed_run(2, faces, 40, 25, picks, false);
    const Run one = primed_run(1, faces, 40, 25, picks, true);
    CHECK(one.primed == 1000 && one.broke_when_primed == one.primed);
    CHECK(team.primed == 1000 && team.broke_when_primed == team.primed);
#ifdef _OPENMP
    CHECK(team.split == 3);  // (the owned pass ran on two threads)
#endif
    CHECK(one.rows == team.rows && one.broken == team.broken);
    CHECK(one.position.size() == team.position.size() &&
          std::memcmp(one.position.data(), team.position.data(),
                      one.position.size() * sizeof(Vec3<double>)) == 0);
    std::printf("crack faces %s: %zu rows, %zu broken, positions of 1 and 2 threads %s\n",
                faces ? "on" : "off", team.rows, team.broken,
                std::memcmp(one.position.data(), team.position.data(),
                            one.position.size() * sizeof(Vec3<double>)) == 0 ? "identical" : "differ");
  }
}

}  // namespace

int main() {
  primed_law_breaks();
  thread_count_independence();
  return check::report("test_forced_breaks");
}
