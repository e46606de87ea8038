#pragma once
// The bdem side of the YADE comparison (docs/PEERS.md): a monotonic uniaxial
// compression of a packing with bdem's CPM-equivalent bond law
// (laws/cpm_bond.hpp), under the boundary conditions of YADE's
// UniaxialStrainer as YADE's examples/concrete/uniax.py runs it, so that the
// YADE script (benchmarks/peers/yade_cpm_compression.py) and this code run
// the same physics on the same packing file:
//
//  * bonds: every pair with |d| <= (1 + gamma)(r_i + r_j), gamma = 0.5
//    (YADE: interactionDetectionFactor = aabbEnlargeFactor = 1.5 at the first
//    step), one material, no bond is ever removed (omegaThreshold 1);
//  * boundary: the particles within boundary_factor (2.2) radii of either end
//    face (z) are the strained ones (YADE's utils.negPosExtremeIds); their
//    axial velocity is prescribed, +-strain_rate L0 / 2, and their axial
//    force is not integrated (YADE: blockedDOFs along the axis); laterally and
//    in rotation they are free. L0 = z distance between the reference
//    particles, the lowest index of each end set.
//  * start: the first step is taken at rest (it only bonds, in YADE); after
//    it every other particle gets the linear axial velocity profile between
//    the end velocities (YADE: setSpeeds = True, done by the strainer's init
//    after the first NewtonIntegrator pass), the end particles their speed.
//  * integration: leapfrog with local (Cundall) damping on both codes; the
//    same forced time step.
//  * measurements, compression positive: stress = (sum F_z over the top set -
//    sum F_z over the bottom set) / (2 A), A = pi D^2 / 4 of the packing's
//    cylinder; strain = -(change in z distance of the reference particles) /
//    L0, both at the positions the forces were computed at.
//
// Everything here uses only the engine's public API (Simulation, its
// Boundary, particles(), bonds(), step()), so it builds against any engine
// version that has it.
#include <bdem/core/error.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/integrate/leapfrog.hpp>
#include <bdem/laws/cpm_bond.hpp>
#include <bdem/laws/linear_contact.hpp>
#include <bdem/packing/bonding.hpp>
#include <bdem/packing/packing.hpp>
#include <bdem/search/cell_grid.hpp>
#include <bdem/simulation.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <sys/resource.h>

namespace bdem::peers {

struct CpmModel {
  using Scalar = double;
  using BondLaw = CpmBond<double>;
  using ContactLaw = LinearContact<double>;
  using NeighbourSearch = CellGridSearch<double>;
  using Integrator = Leapfrog<double>;
};
using CpmSimulation = Simulation<CpmModel>;
using CpmTable = PhaseTable<CpmBond<double>::Params, LinearContact<double>::Params>;

struct UniaxialSettings {
  CpmBond<double>::Params bond{};   // YADE uniax.py's CpmMat (the law's defaults)
  double density = 4800;            // [kg/m^3], uniax.py
  double gamma = 0.5;               // Eq. 1; YADE interactionDetectionFactor - 1
  double damping = 0.4;             // Cundall local damping, uniax.py
  double strain_rate = 0.5;         // compression positive [1/s]; uniax.py: -0.5 (YADE sign)
  double boundary_factor = 2.2;     // utils.uniaxialTestFeatures(distFactor=2.2)
  double dt = 0;                    // 0: min(0.8 PWaveTimeStep, bdem's critical estimate)
  double area = 0;                  // 0: pi D^2 / 4 of the packing's cylinder
  std::uint64_t output_every = 20;  // [steps]
  double stop_ratio = 0.5;          // stop once past the peak with stress < stop_ratio * peak
  double max_strain = 5e-3;         // stop at this strain
  // Cycles (empty: monotonic): load to each of these strains (increasing),
  // then unload until the stress falls to unload_stress, reload to the
  // next; after the last, load to max_strain. The stop criteria apply
  // only after the last cycle.
  std::vector<double> unload_strains;
  double unload_stress = 0.5e6;     // [Pa]
  std::uint64_t max_steps = 0;      // stop after this many steps (0: no limit)
  // Sort the particles along a Hilbert curve before loading (engine feature,
  // for locality; the end sets and reference particles stay the same
  // particles). Off in the comparison: both codes keep the file's order.
  bool reorder = false;

  void validate() const {
    bond.validate("CPM bond");
    require_positive(density, "density");
    require_positive(gamma, "gamma");
    require(damping >= 0 && damping < 1, "damping", damping, "must lie in [0, 1)");
    require_positive(strain_rate, "strain_rate");
    require_positive(boundary_factor, "boundary_factor");
    require_non_negative(dt, "dt");
    require_non_negative(area, "area");
    require(output_every >= 1, "output_every", output_every, "must be >= 1");
    require(stop_ratio > 0 && stop_ratio < 1, "stop_ratio", stop_ratio, "must lie in (0, 1)");
    require_positive(max_strain, "max_strain");
    for (std::size_t k = 0; k < unload_strains.size(); ++k)
      require(unload_strains[k] > (k ? unload_strains[k - 1] : 0.0) && unload_strains[k] < max_strain,
              "unload_strains", unload_strains[k], "must increase from 0 and stay below max_strain");
    require_non_negative(unload_stress, "unload_stress");
  }
};

// Contacts between particles that were not bonded: YADE's non-cohesive CPM
// interaction (created after iteration 10: kn = E pi r_min^2 / L0 with L0 ~
// r_i + r_j, ks = poisson kn, friction tan(phi), no cohesion). For equal
// radii the linear contact's k_n = 2 E_c R* matches with E_c = pi E / 2. In
// the runs of docs/PEERS.md no such contact ever forms (every pair closer
// than 3 r is bonded and no bond is removed).
inline LinearContact<double>::Params cpm_contact(const CpmBond<double>::Params& b) {
  return {pi<double> / 2 * b.young, b.poisson, b.tanFrictionAngle};
}

// One material: every particle of the packing gets phase 0 and `density`.
inline ParticleStore<double> cpm_particles(const Packing<double>& packing, double density) {
  ParticleStore<double> particles;
  particles.reserve(packing.size());
  for (std::size_t k = 0; k < packing.size(); ++k)
    particles.add(packing.position[k], packing.radius[k], density, PhaseId(0));
  return particles;
}

inline CpmTable cpm_table(const UniaxialSettings& s) {
  CpmTable table({"cpm"});
  table.set_bond(0, 0, s.bond);
  table.set_contact_all(cpm_contact(s.bond));
  return table;
}

// YADE's PWaveTimeStep: min r / sqrt(E / rho).
inline double pwave_time_step(const ParticleStore<double>& p, double young, double density) {
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < p.size(); ++k) dt = std::min(dt, p.radius[k] / std::sqrt(young / density));
  return dt;
}

// One row of curve.csv (the same columns as the YADE script writes).
struct PeerRow {
  std::uint64_t step = 0;
  double time = 0, strain = 0, stress = 0, stress_top = 0, stress_bottom = 0;
  std::uint64_t bonds = 0, damaged_bonds = 0, contacts = 0;
  double wall = 0;  // loading-loop wall time since step 1 [s]
};

inline std::vector<std::string> curve_columns() {
  return {"step", "time", "strain", "stress", "stress_top", "stress_bottom",
          "bonds", "damaged_bonds", "contacts", "wall_s"};
}

// The strained end sets of YADE's UniaxialStrainer, as a Simulation
// boundary plus the velocity update between steps (see the file comment).
// Any Simulation (the CPM model here, the concrete model for LAMMPS'
// comparison in examples/lammps).
template <class Sim>
class StrainerBoundary {
public:
  // `original`: the file index of each particle (after a reordering), so
  // that the end sets list the same particles in the same order as YADE's.
  StrainerBoundary(Sim& sim, const UniaxialSettings& s, double area,
                   const std::vector<Index>* original = nullptr)
      : sim_(sim), area_(area), unload_strains_(s.unload_strains), unload_stress_(s.unload_stress) {
    const auto& p = sim.particles();
    double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
    for (std::size_t k = 0; k < p.size(); ++k) {
      zmin = std::min(zmin, p.position[k].z() - p.radius[k]);
      zmax = std::max(zmax, p.position[k].z() + p.radius[k]);
    }
    is_end_.assign(p.size(), 0);
    for (std::size_t k = 0; k < p.size(); ++k) {
      // utils.negPosExtremeIds: pos - f r <= min, pos + f r >= max.
      if (p.position[k].z() - p.radius[k] * s.boundary_factor <= zmin) {
        bottom_.push_back(Index(k));
        is_end_[k] = 1;
      }
      if (p.position[k].z() + p.radius[k] * s.boundary_factor >= zmax) {
        top_.push_back(Index(k));
        is_end_[k] = 1;
      }
    }
    require(!bottom_.empty() && !top_.empty(), "strainer end sets", bottom_.size(),
            "need particles at both ends");
    if (original) {
      auto by_file_index = [&](Index a, Index b) { return (*original)[a] < (*original)[b]; };
      std::sort(bottom_.begin(), bottom_.end(), by_file_index);
      std::sort(top_.begin(), top_.end(), by_file_index);
    }
    z_bottom0_ = p.position[bottom_.front()].z();
    z_top0_ = p.position[top_.front()].z();
    length0_ = z_top0_ - z_bottom0_;
    require_positive(length0_, "strainer reference length");
    speed_ = s.strain_rate * length0_;  // compression positive: ends approach at this speed
    sim.add_boundary([this](Sim& sm) { apply(sm); });
  }
  StrainerBoundary(const StrainerBoundary&) = delete;
  StrainerBoundary& operator=(const StrainerBoundary&) = delete;

  // After each step (YADE: the strainer after NewtonIntegrator): the end
  // particles' axial speed (reversed between an unload strain and the
  // unload stress); after the first, the interior profile too.
  void after_step(Sim& sim) {
    auto& p = sim.particles();
    if (!started_) {
      started_ = true;
      const double p0 = z_bottom0_, p1 = z_top0_;
      for (std::size_t k = 0; k < p.size(); ++k) {
        if (is_end_[k]) continue;
        const double t = (p.position[k].z() - p0) / (p1 - p0);
        p.velocity[k].z() = speed_ / 2 - t * speed_;  // +v/2 at the bottom, -v/2 at the top
      }
    }
    if (direction_ > 0 && cycle_ < unload_strains_.size() && strain_ >= unload_strains_[cycle_]) {
      direction_ = -1;
    } else if (direction_ < 0 && stress() <= unload_stress_) {
      direction_ = +1;
      ++cycle_;
    }
    for (Index k : bottom_) p.velocity[k].z() = direction_ * speed_ / 2;
    for (Index k : top_) p.velocity[k].z() = -direction_ * speed_ / 2;
  }

  // +1 loading, -1 unloading; whether every cycle is done.
  int direction() const { return direction_; }
  bool cycles_done() const { return cycle_ >= unload_strains_.size(); }

  double length0() const { return length0_; }
  double speed() const { return speed_; }
  const std::vector<Index>& bottom() const { return bottom_; }
  const std::vector<Index>& top() const { return top_; }
  std::size_t bottom_count() const { return bottom_.size(); }
  std::size_t top_count() const { return top_.size(); }
  Index bottom_reference() const { return bottom_.front(); }
  Index top_reference() const { return top_.front(); }
  // Of the last step, at the positions its forces were computed at.
  double strain() const { return strain_; }
  double stress() const { return 0.5 * (stress_top_ + stress_bottom_); }
  double stress_top() const { return stress_top_; }
  double stress_bottom() const { return stress_bottom_; }

private:
  void apply(Sim& sim) {
    auto& p = sim.particles();
    double top = 0, bottom = 0;
    for (Index k : top_) {
      top += p.force[k].z();
      p.force[k].z() = 0;  // axial DOF blocked: the velocity stays as prescribed
    }
    for (Index k : bottom_) {
      bottom += p.force[k].z();
      p.force[k].z() = 0;
    }
    stress_top_ = top / area_;
    stress_bottom_ = -bottom / area_;
    const double length = p.position[top_.front()].z() - p.position[bottom_.front()].z();
    strain_ = -(length / length0_ - 1);
  }

  Sim& sim_;
  double area_;
  std::vector<Index> bottom_, top_;
  std::vector<std::uint8_t> is_end_;
  double z_bottom0_ = 0, z_top0_ = 0, length0_ = 0, speed_ = 0;
  double strain_ = 0, stress_top_ = 0, stress_bottom_ = 0;
  bool started_ = false;
  std::vector<double> unload_strains_;
  double unload_stress_ = 0;
  std::size_t cycle_ = 0;
  int direction_ = +1;
};

using UniaxialStrainerBoundary = StrainerBoundary<CpmSimulation>;

template <class Sim>
struct UniaxialRunOf {
  std::unique_ptr<Sim> sim;
  std::unique_ptr<StrainerBoundary<Sim>> strainer;
  std::size_t bonds0 = 0;
  double dt = 0, dt_pwave = 0, dt_critical = 0, area = 0;
};

inline double packing_area(const Packing<double>& packing, double area) {
  if (area > 0) return area;
  require(packing.domain.kind == "cylinder", "packing domain", packing.domain.kind,
          "must be a cylinder (or give the cross-section area)");
  const double d = packing.domain.get("diameter");
  return pi<double> * 0.25 * d * d;
}

using UniaxialRun = UniaxialRunOf<CpmSimulation>;

inline UniaxialRun make_uniaxial_run(const Packing<double>& packing, const UniaxialSettings& s) {
  s.validate();
  SimulationSettings<double> ss;
  ss.local_damping = s.damping;
  UniaxialRun r;
  r.sim = std::make_unique<CpmSimulation>(cpm_particles(packing, s.density), cpm_table(s), ss);
  r.bonds0 = r.sim->create_bonds(BondingRule<double>{s.gamma, 1.0});
  r.area = packing_area(packing, s.area);
  std::vector<Index> order;
  if (s.reorder) {
#if defined(BDEM_SIMULATION_HAS_REORDER)
    order = r.sim->reorder_particles(SpaceFillingCurve::hilbert);
#else
    throw Error("reorder: this engine cannot reorder particles");
#endif
  }
  r.strainer = std::make_unique<UniaxialStrainerBoundary>(*r.sim, s, r.area, s.reorder ? &order : nullptr);
  r.dt_pwave = pwave_time_step(r.sim->particles(), s.bond.young, s.density);
  r.dt_critical = r.sim->critical_time_step();
  r.dt = s.dt > 0 ? s.dt : std::min(0.8 * r.dt_pwave, r.dt_critical);
  r.sim->set_time_step(r.dt);
  return r;
}

// Process CPU time, all threads (getrusage; the YADE script uses the same).
inline double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec) + double(u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_stime.tv_usec);
}

inline std::uint64_t damaged_bonds(const CpmSimulation& sim) {
  std::uint64_t n = 0;
  for (const auto& st : sim.bonds().state) n += st.omega > 0;
  return n;
}
// Any other law: the damage of the bonds' last response.
template <class Sim>
std::uint64_t damaged_bonds(const Sim& sim) {
  std::uint64_t n = 0;
  for (const double d : sim.bonds().damage) n += d > 0;
  return n;
}

struct UniaxialResult {
  std::vector<PeerRow> rows;
  std::uint64_t steps = 0;        // steps taken (the first, at rest, included)
  double wall = 0;                // loading loop (steps 2..steps) [s]
  double cpu = 0;                 // process CPU time of the loop (all threads) [s]
  double interaction_steps = 0;   // sum over timed steps of (bonds + touching contacts)
  double peak = 0, strain_at_peak = 0;
  bool stopped_after_peak = false;
};

// Runs to the stop criterion, recording a row after every output_every-th
// step (and after the last one). `on_row` sees each row.
template <class Sim>
UniaxialResult run_uniaxial(UniaxialRunOf<Sim>& r, const UniaxialSettings& s,
                                   const std::function<void(const PeerRow&)>& on_row = {}) {
  using clock = std::chrono::steady_clock;
  auto& sim = *r.sim;
  auto& st = *r.strainer;
  UniaxialResult out;
  auto record = [&](double wall) {
    PeerRow row;
    row.step = sim.step_count();
    row.time = double(sim.time());
    row.strain = st.strain();
    row.stress = st.stress();
    row.stress_top = st.stress_top();
    row.stress_bottom = st.stress_bottom();
    row.bonds = std::as_const(sim).bonds().size();
    row.damaged_bonds = damaged_bonds(sim);
    row.contacts = sim.active_contacts();
    row.wall = wall;
    out.rows.push_back(row);
    if (on_row) on_row(row);
  };
  // The first step, at rest (YADE: the bonding step, not timed there either).
  sim.step();
  st.after_step(sim);
  record(0);
  double wall = 0;
  for (;;) {
    // Rows at multiples of output_every (as the YADE script records them).
    std::uint64_t chunk = s.output_every - sim.step_count() % s.output_every;
    if (s.max_steps > 0) chunk = std::min(chunk, s.max_steps - std::min(s.max_steps, sim.step_count()));
    if (chunk == 0) break;
    const auto t0 = clock::now();
    const double c0 = process_cpu_seconds();
    for (std::uint64_t k = 0; k < chunk; ++k) {
      sim.step();
      st.after_step(sim);
      // (the const accessor: the other one sums the bond energy and drops the
      // engine's cached incidence and team routes, for callers that edit bonds)
      out.interaction_steps += double(std::as_const(sim).bonds().size() + sim.active_contacts());
    }
    wall += std::chrono::duration<double>(clock::now() - t0).count();
    out.cpu += process_cpu_seconds() - c0;
    record(wall);
    const PeerRow& row = out.rows.back();
    if (row.stress > out.peak) {
      out.peak = row.stress;
      out.strain_at_peak = row.strain;
    }
    if (!st.cycles_done()) continue;
    if (row.strain > out.strain_at_peak && row.stress < s.stop_ratio * out.peak) {
      out.stopped_after_peak = true;
      break;
    }
    if (row.strain >= s.max_strain) break;
    if (s.max_steps > 0 && sim.step_count() >= s.max_steps) break;
  }
  out.steps = sim.step_count();
  out.wall = wall;
  return out;
}

// --- the curve's characteristics (compare.py computes the same) -------------

struct CurveSummary {
  double peak = 0, strain_at_peak = 0;
  double modulus = 0;  // least-squares slope of stress on strain, 10 %..40 % of the peak, pre-peak
  std::size_t modulus_points = 0;
};

// `window_peak` > 0: fit E0 over 10-40 % of that stress instead of the
// curve's own peak (for a curve cut off before its peak).
template <class Row>
CurveSummary summarise(const std::vector<Row>& rows, double window_peak = 0) {
  CurveSummary c;
  std::size_t at = 0;
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (rows[k].stress > c.peak) {
      c.peak = rows[k].stress;
      c.strain_at_peak = rows[k].strain;
      at = k;
    }
  const double w = window_peak > 0 ? window_peak : c.peak;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k <= at && k < rows.size(); ++k) {
    const double y = rows[k].stress;
    if (y < 0.1 * w || y > 0.4 * w) continue;
    const double x = rows[k].strain;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  c.modulus_points = n;
  if (n >= 2) c.modulus = (double(n) * sxy - sx * sy) / (double(n) * sxx - sx * sx);
  return c;
}

}  // namespace bdem::peers
