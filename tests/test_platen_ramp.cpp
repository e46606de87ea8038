// The rig's speed ramp at segment starts (RigSettings::reversal_strain), on
// a small elastic bonded cylinder through load -> unload -> reload:
//  * with the ramp, the platen velocity changes by at most the half-cosine's
//    largest step (pi/2 x the change / ramp steps) from one step to the next,
//    passes continuously from loading to unloading speed and back, and is
//    exactly the segment's speed once the ramp time is over;
//  * the platen's travel during a ramp is the integral of the half-cosine;
//  * without it (reversal_strain = 0) the velocity jumps by twice the speed
//    in one step, as before the option existed;
//  * a negative reversal_strain is refused, naming the setting.
#include "check.hpp"
#include "engine_fixtures.hpp"

#include <cmath>

using namespace bdem;
using Vec = Vec3<double>;
using Sim = Simulation<fixtures::ElasticModel>;

namespace {

struct Trace {
  double largest_step = 0;       // largest |v(n+1) - v(n)|
  double speed = 0, ramp_time = 0, dt = 0;
  int reversals = 0;             // sign changes of the velocity
  bool full_speed_after_ramp = true;
  double worst_travel = 0;       // ramp travel error / (speed x ramp time)
  int ramps_measured = 0;
};

Trace run(double reversal_strain) {
  const double r = 1e-3, young = 10e9;
  const ParticleStore<double> p = fixtures::lattice_cylinder(r, 3, 8);
  SimulationSettings<double> settings;
  settings.local_damping = 0.3;
  Sim sim(p, fixtures::one_phase_table(young, 0.5), settings);
  sim.create_bonds({0.05, 1.0});
  Protocol protocol;
  protocol.segments = {{SegmentKind::load_to_strain, 2e-4},
                       {SegmentKind::unload_to_stress, 2e5},
                       {SegmentKind::load_to_strain, 3e-4}};
  RigSettings<double> rs;
  rs.strain_rate = 0.2;
  rs.reversal_strain = reversal_strain;
  CompressionRig<Sim> rig(sim, protocol, rs, {young, 0.5, 0.3});

  Trace t;
  t.dt = sim.time_step();
  t.speed = rs.strain_rate * rig.height0();
  t.ramp_time = reversal_strain / rs.strain_rate;
  double v_prev = rig.top().velocity();
  double segment_start_time = 0, z_start = rig.top().position(), v_from = v_prev;
  std::size_t segment = rig.segment();
  while (!rig.finished()) {
    sim.step();
    const double v = rig.top().velocity();
    if (!rig.finished()) t.largest_step = std::max(t.largest_step, std::abs(v - v_prev));
    if (v * v_prev < 0) ++t.reversals;
    v_prev = v;
    if (rig.segment() != segment) {
      segment = rig.segment();
      segment_start_time = sim.time();
      z_start = rig.top().position();
      v_from = v;
      continue;
    }
    const double in_segment = sim.time() - segment_start_time;
    const double target = protocol.segments[segment].kind == SegmentKind::load_to_strain ? -t.speed : t.speed;
    if (in_segment > t.ramp_time + 2 * t.dt && v != target) t.full_speed_after_ramp = false;
    // Travel over the ramp: (v_from + v_to) / 2 x T for a half-cosine.
    if (t.ramp_time > 0 && std::abs(in_segment - t.ramp_time) < 0.5 * t.dt) {
      const double expected = 0.5 * (v_from + target) * t.ramp_time;
      const double travel = rig.top().position() - z_start;
      t.worst_travel = std::max(t.worst_travel, std::abs(travel - expected) / (t.speed * t.ramp_time));
      ++t.ramps_measured;
    }
  }
  return t;
}

}  // namespace

int main() {
  const double ramp = 2e-5;  // strain; ramp time 1e-4 s at 0.2 /s
  const Trace with = run(ramp);
  const double ramp_steps = with.ramp_time / with.dt;
  const double bound = 0.5 * 3.14159265358979 * (2 * with.speed) / ramp_steps;
  std::printf("ramp: %.0f steps, largest velocity step %.4g m/s (bound %.4g, speed %.4g), "
              "reversals %d, ramps measured %d, travel error %.3g\n",
              ramp_steps, with.largest_step, bound, with.speed, with.reversals,
              with.ramps_measured, with.worst_travel);
  CHECK(ramp_steps > 100);
  CHECK(with.largest_step <= bound * 1.01);
  CHECK(with.largest_step > 0.5 * bound);  // the ramp is as steep as it should be
  CHECK(with.reversals == 2);
  CHECK(with.full_speed_after_ramp);
  CHECK(with.ramps_measured >= 2);
  CHECK(with.worst_travel < 0.02);

  const Trace jump = run(0);
  std::printf("no ramp: largest velocity step %.4g m/s (2 x speed = %.4g)\n", jump.largest_step,
              2 * jump.speed);
  CHECK(std::abs(jump.largest_step - 2 * jump.speed) < 1e-12 * jump.speed);
  CHECK(jump.full_speed_after_ramp);

  RigSettings<double> bad;
  bad.reversal_strain = -1e-4;
  CHECK_THROWS_WITH(bad.validate(), "reversal_strain");
  return check::report("test_platen_ramp");
}
