// Bad input gets a bdem::Error whose message names the field and the value
// (DESIGN.md, Conventions). One case per block.
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <limits>

using namespace bdem;
using Vec = Vec3<double>;
using Sim = Simulation<fixtures::ElasticModel>;

static ParticleStore<double> pair_of_particles(PhaseId phase = 0) {
  ParticleStore<double> p;
  p.add(Vec(0, 0, 0), 1e-3, 2400, phase);
  p.add(Vec(2e-3, 0, 0), 1e-3, 2400, phase);
  return p;
}

int main() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  std::puts("zero radius");
  { ParticleStore<double> p; CHECK_THROWS_WITH(p.add(Vec(0, 0, 0), 0.0, 2400, 0), "particle 0 radius", "= 0", "> 0"); }
  std::puts("negative radius");
  { ParticleStore<double> p; CHECK_THROWS_WITH(p.add(Vec(0, 0, 0), -1e-3, 2400, 0), "radius", "-0.001"); }
  std::puts("zero mass");
  { ParticleStore<double> p; CHECK_THROWS_WITH(p.add_with_mass(Vec(0, 0, 0), 1e-3, 0.0, 1.0, 0), "particle 0 mass", "= 0"); }
  std::puts("negative density");
  { ParticleStore<double> p; CHECK_THROWS_WITH(p.add(Vec(0, 0, 0), 1e-3, -5.0, 0), "density", "-5"); }
  std::puts("NaN position");
  { ParticleStore<double> p; CHECK_THROWS_WITH(p.add(Vec(0, nan, 0), 1e-3, 2400, 0), "position[1]", "nan", "finite"); }
  std::puts("infinite position");
  { ParticleStore<double> p; CHECK_THROWS_WITH(p.add(Vec(inf, 0, 0), 1e-3, 2400, 0), "position[0]", "inf"); }
  std::puts("gamma <= 0");
  {
    Sim sim(pair_of_particles(), fixtures::one_phase_table());
    CHECK_THROWS_WITH(sim.create_bonds({0.0, 1.0}), "bonding gamma", "= 0");
    CHECK_THROWS_WITH(sim.create_bonds({-0.1, 1.0}), "bonding gamma", "-0.1");
  }
  std::puts("phase id outside the table");
  { CHECK_THROWS_WITH(Sim(pair_of_particles(3), fixtures::one_phase_table()), "phase id = 3", "1 phases"); }
  std::puts("missing contact entry");
  {
    fixtures::ElasticTable t({"aggregate", "mortar"});
    t.set_no_bond(0, 0); t.set_bond(0, 1, {1e9, 0.3}); t.set_bond(1, 1, {1e9, 0.3});
    t.set_contact(0, 0, {1e9, 0.5, 0.5});
    t.set_contact(1, 1, {1e9, 0.5, 0.5});
    CHECK_THROWS_WITH(Sim(pair_of_particles(), t), "contact aggregate-mortar", "missing table entry");
  }
  std::puts("missing bond entry");
  {
    fixtures::ElasticTable t({"aggregate", "mortar"});
    t.set_no_bond(0, 0); t.set_bond(1, 1, {1e9, 0.3});
    t.set_contact_all({1e9, 0.5, 0.5});
    CHECK_THROWS_WITH(t.validate(), "bond aggregate-mortar", "missing table entry");
  }
  std::puts("unknown phase name");
  { CHECK_THROWS_WITH(fixtures::one_phase_table().phase("steel"), "phase name = steel", "mortar"); }
  std::puts("invalid bond parameters");
  {
    fixtures::ElasticTable t({"mortar"});
    CHECK_THROWS_WITH(t.set_bond(0, 0, {-1e9, 0.3}), "bond mortar-mortar young", "-1000000000");
  }
  std::puts("time step above the critical estimate");
  {
    Sim sim(pair_of_particles(), fixtures::one_phase_table());
    sim.create_bonds({0.1, 1.0});
    const double critical = sim.critical_time_step();
    CHECK_THROWS_WITH(sim.set_time_step(2 * critical), "time step", "critical estimate");
    sim.set_time_step(0.5 * critical);  // accepted
    CHECK(sim.time_step() == 0.5 * critical);
  }
  std::puts("damping outside [0, 1)");
  {
    SimulationSettings<double> s; s.local_damping = 1.0;
    CHECK_THROWS_WITH(Sim(pair_of_particles(), fixtures::one_phase_table(), s), "local_damping = 1");
  }
  std::puts("mass scaling <= 0");
  {
    SimulationSettings<double> s; s.mass_scaling = 0;
    CHECK_THROWS_WITH(Sim(pair_of_particles(), fixtures::one_phase_table(), s), "mass_scaling = 0");
  }
  std::puts("coincident bonded particles");
  {
    ParticleStore<double> p;
    p.add(Vec(0, 0, 0), 1e-3, 2400, 0);
    p.add(Vec(0, 0, 0), 1e-3, 2400, 0);
    Sim sim(p, fixtures::one_phase_table());
    CHECK_THROWS_WITH(sim.create_bonds({0.1, 1.0}), "bond 0 length", "same position");
  }
  return check::report("bad_input");
}
