#pragma once
// Uniaxial compression rig (MODEL.md 4): two rigid platens normal to z, the
// bottom one fixed, the top one driven by a Protocol at a prescribed strain
// rate. Measurements, compression positive (also in tension, which makes
// both negative):
//   axial strain  = platen approach / initial height H0,
//   axial stress  = mean platen force / initial cross-section A0,
//   lateral strain = mean radial displacement / mean initial radius of the
//                    mantle particles near mid-height (positive: expansion).
// The rig is a boundary of the Simulation: each step it applies the platen
// forces, measures, moves to the next protocol segment when the current
// one is done, and moves the top platen.
//
// Direct tension (glued platens): when the protocol pulls (pull_to_strain)
// or RigSettings::glue_ends is set, the particles whose surface lies within
// glue_depth of an end face at the start are glued to that platen
// (GluedLayer, rig/platen.hpp): they move with it without rotating, and
// the force that holds them (minus the resultant of all other forces on
// them) adds to the platen's contact force. A pull moves the top platen
// away at the strain rate; the stress then is negative (tension), the
// strain negative (elongation). Tensile strength and fracture energy from
// the curve rows: rig/tension.hpp.
#include <bdem/core/error.hpp>
#include <bdem/rig/platen.hpp>
#include <bdem/rig/protocol.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace bdem {

template <class S>
struct RigSettings {
  S strain_rate = S(0.1);   // platen speed / H0 [1/s], loading and unloading
  S area = S(0);            // A0 [m^2]; 0: pi R^2 of the sample's radial extent (cylinder)
  S mantle_band = S(0.2);   // height of the mid-height band for lateral strain, / H0
  S mantle_depth = S(2);    // mantle: within this many mean radii of the outer surface
  // Strain over which the platen changes speed at a segment start (load ->
  // unload -> reload): a half-cosine ramp from the old to the new velocity
  // in time reversal_strain / strain_rate. 0: the speed jumps, which sends
  // a stress wave of about rho c dv through the sample at every reversal.
  S reversal_strain = S(0);
  // Glued platens (see above): always when the protocol pulls; with
  // glue_ends also for a protocol that does not (a compression test
  // between glued platens). glue_depth [m]: how far from an end face a
  // particle's surface may lie to be glued; 0: the mean particle radius.
  bool glue_ends = false;
  S glue_depth = S(0);

  void validate() const {
    require_positive(strain_rate, "rig strain_rate");
    require_non_negative(glue_depth, "rig glue_depth");
    require_non_negative(reversal_strain, "rig reversal_strain");
    require_non_negative(area, "rig area");
    require_in_range(mantle_band, S(0.01), S(1), "rig mantle_band");
    require_positive(mantle_depth, "rig mantle_depth");
  }
};

template <class Sim>
class CompressionRig {
public:
  using S = typename Sim::Scalar;
  using Law = typename Sim::ContactLawType;
  using PlatenType = Platen<Law>;

  CompressionRig(Sim& sim, Protocol protocol, RigSettings<S> settings,
                 const typename Law::Params& platen_contact)
      : sim_(sim), protocol_(std::move(protocol)), settings_(settings),
        bottom_(lowest(sim.particles()), +1, platen_contact),
        top_(highest(sim.particles()), -1, platen_contact) {
    settings_.validate();
    protocol_.validate("protocol");
    const auto& p = sim.particles();
    require(p.size() >= 2, "rig particle count", p.size(), "a sample needs particles");
    height0_ = top_.position() - bottom_.position();
    // Axis through the centroid; radial extent for the default area.
    Vec3<S> c = Vec3<S>::Zero();
    for (const auto& x : p.position) c += x;
    c /= S(p.size());
    axis_ = {c.x(), c.y()};
    S reach = 0, mean_r = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      reach = std::max(reach, radial(p.position[k]) + p.radius[k]);
      mean_r += p.radius[k] / S(p.size());
    }
    area0_ = settings_.area > S(0) ? settings_.area : pi<S> * reach * reach;
    const S mid = S(0.5) * (top_.position() + bottom_.position());
    for (std::size_t k = 0; k < p.size(); ++k)
      if (std::abs(p.position[k].z() - mid) <= S(0.5) * settings_.mantle_band * height0_ &&
          radial(p.position[k]) + p.radius[k] >= reach - settings_.mantle_depth * mean_r) {
        mantle_.push_back(Index(k));
        mantle_r0_.push_back(radial(p.position[k]));
      }
    require(!mantle_.empty(), "rig mantle particles", 0, "none found near mid-height");
    // Each platen scans the particles within a mean radius of it, renewed
    // when the moves could have closed that band: the same forces, without
    // reading every particle.
    bottom_.set_near_band(mean_r);
    top_.set_near_band(mean_r);
    glued_ = settings_.glue_ends || protocol_.pulls();
    if (glued_) {
      const S depth = settings_.glue_depth > S(0) ? settings_.glue_depth : mean_r;
      bottom_glue_.glue(p, bottom_.position(), +1, depth);
      top_glue_.glue(p, top_.position(), -1, depth);
      for (const Index k : top_glue_.particles())
        require(!bottom_glue_.contains(k), "rig glue_depth", depth,
                detail::concat("particle ", k, " would be glued to both platens (height ", height0_, " m)"));
    }
    // The platens act particle by particle: in runs (Platen::prepare,
    // scan, finish), which apply() sums.
    sim.add_boundary(typename Sim::Boundary{
        [this](Sim& s) { apply(s); },
        [this](const Sim& s, std::vector<S>& k) {
          bottom_.add_stiffness(s.particles(), k);
          top_.add_stiffness(s.particles(), k);
        },
        {},
        [this](Sim& s, std::size_t runs) {
          bottom_.prepare(s.particles().size(), runs, s.motion());
          top_.prepare(s.particles().size(), runs, s.motion());
          run_dt_ = s.time_step();
        },
        [this](Sim& s, std::size_t run, std::size_t k0, std::size_t k1) {
          bottom_.scan(s.particles(), run_dt_, run, k0, k1);
          top_.scan(s.particles(), run_dt_, run, k0, k1);
        },
        // (the glue writes particles in apply(): before the integration)
        !glued_});
    start_segment(0);
  }
  CompressionRig(const CompressionRig&) = delete;
  CompressionRig& operator=(const CompressionRig&) = delete;

  bool finished() const { return segment_ >= protocol_.segments.size(); }
  std::size_t segment() const { return segment_; }
  const Protocol& protocol() const { return protocol_; }
  // Cycle number: 1 + the number of completed unloadings.
  std::size_t cycle() const { return cycle_; }

  S height0() const { return height0_; }
  S area0() const { return area0_; }
  S strain() const { return (height0_ - (top_.position() - bottom_.position())) / height0_; }
  S stress() const { return S(0.5) * (top_force() + bottom_force()) / area0_; }
  S top_stress() const { return top_force() / area0_; }
  S bottom_stress() const { return bottom_force() / area0_; }
  // Axial force of each platen on the sample (positive: pushing): contact
  // and, with glued ends, glue.
  S top_force() const { return top_.force() + (glued_ ? top_glue_.force() : S(0)); }
  S bottom_force() const { return bottom_.force() + (glued_ ? bottom_glue_.force() : S(0)); }
  // Whether the ends are glued, and the glued particles.
  bool glued() const { return glued_; }
  const GluedLayer<S>& top_glue() const { return top_glue_; }
  const GluedLayer<S>& bottom_glue() const { return bottom_glue_; }
  S lateral_strain() const {
    S sum = 0, sum0 = 0;
    const auto& x = sim_.particles().position;
    for (std::size_t m = 0; m < mantle_.size(); ++m) {
      sum += radial(x[mantle_[m]]) - mantle_r0_[m];
      sum0 += mantle_r0_[m];
    }
    return sum / sum0;
  }
  S platen_stored_energy() const { return top_.stored_energy() + bottom_.stored_energy(); }
  std::size_t mantle_count() const { return mantle_.size(); }
  const PlatenType& top() const { return top_; }
  const PlatenType& bottom() const { return bottom_; }
  const RigSettings<S>& settings() const { return settings_; }
  // Set when the segment changed in the last step (outputs record the turn).
  bool segment_changed() const { return changed_; }

  // Checkpoints (io/checkpoint.hpp): the protocol position (segment, time
  // in it, cycle), both platens and the reference geometry measured at the
  // start. The protocol and the settings must be those of the stored run.
  template <class Archive>
  void checkpoint(Archive& ar) {
    ar.section("rig");
    std::string segments;  // the protocol on one line, for the message
    for (const auto& g : protocol_.segments)
      segments += detail::concat(segments.empty() ? "" : ", ", to_string(g.kind), " ", g.target);
    ar.expect(segments, "rig protocol");
    ar.expect(settings_.strain_rate, "rig strain_rate");
    ar.expect(settings_.area, "rig area");
    ar.expect(settings_.mantle_band, "rig mantle_band");
    ar.expect(settings_.mantle_depth, "rig mantle_depth");
    ar(bottom_); ar(top_);
    ar(height0_); ar(area0_); ar(axis_); ar(mantle_); ar(mantle_r0_);
    ar.expect(settings_.reversal_strain, "rig reversal_strain");
    ar(segment_); ar(cycle_); ar(segment_time_); ar(changed_); ar(ramp_from_); ar(ramp_to_);
    if (glued_) {  // (a protocol that does not pull stores what it stored before)
      ar.expect(settings_.glue_depth, "rig glue_depth");
      ar(bottom_glue_); ar(top_glue_);
    }
    if constexpr (Archive::loading) {
      bool ok = mantle_.size() == mantle_r0_.size() && segment_ <= protocol_.segments.size();
      for (const Index m : mantle_) ok = ok && m < sim_.particles().size();
      for (const auto* g : {&bottom_glue_, &top_glue_})
        for (const Index m : g->particles()) ok = ok && m < sim_.particles().size();
      if (!ok) ar.fail("corrupt: rig state out of range");
    }
  }

private:
  static S lowest(const ParticleStore<S>& p) {
    S z = std::numeric_limits<S>::infinity();
    for (std::size_t k = 0; k < p.size(); ++k) z = std::min(z, p.position[k].z() - p.radius[k]);
    return z;
  }
  static S highest(const ParticleStore<S>& p) {
    S z = -std::numeric_limits<S>::infinity();
    for (std::size_t k = 0; k < p.size(); ++k) z = std::max(z, p.position[k].z() + p.radius[k]);
    return z;
  }
  S radial(const Vec3<S>& x) const { return std::hypot(x.x() - axis_[0], x.y() - axis_[1]); }

  void start_segment(std::size_t k) {
    segment_ = k;
    segment_time_ = S(0);
    ramp_from_ = top_.velocity();
    ramp_to_ = S(0);
    if (!finished()) {
      const S speed = settings_.strain_rate * height0_;
      switch (protocol_.segments[k].kind) {
        case SegmentKind::load_to_strain: ramp_to_ = -speed; break;
        case SegmentKind::unload_to_stress: ramp_to_ = +speed; break;
        case SegmentKind::hold: ramp_to_ = S(0); break;
        case SegmentKind::pull_to_strain: ramp_to_ = +speed; break;
      }
    }
    // The end of the run stops the platen at once (nothing is measured after).
    top_.set_velocity(finished() ? S(0) : platen_velocity());
  }

  // Velocity of the top platen at the current time in the segment.
  S platen_velocity() const {
    const S ramp_time = settings_.reversal_strain / settings_.strain_rate;
    if (segment_time_ >= ramp_time) return ramp_to_;
    const S w = S(0.5) * (S(1) - std::cos(pi<S> * segment_time_ / ramp_time));
    return ramp_from_ + (ramp_to_ - ramp_from_) * w;
  }

  bool segment_done() const {
    const Segment& s = protocol_.segments[segment_];
    switch (s.kind) {
      case SegmentKind::load_to_strain: return strain() >= S(s.target);
      // Unloading ends at sigma_min, or if the platen lost the sample.
      case SegmentKind::unload_to_stress: return stress() <= S(s.target) || strain() <= S(0);
      case SegmentKind::hold: return segment_time_ >= S(s.target);
      case SegmentKind::pull_to_strain: return -strain() >= S(s.target);
    }
    return true;
  }

  void apply(Sim& sim) {
    const S dt = sim.time_step();
    auto [w_bottom, slip_bottom] = bottom_.finish();  // (the sums of the runs)
    auto [w_top, slip_top] = top_.finish();
    sim.add_boundary_work(w_bottom + w_top);
    sim.add_friction_dissipation(slip_bottom + slip_top);
    sim.set_boundary_stored_energy(platen_stored_energy());
    // The glue's reactions are this step's forces: measured before the
    // segment test (which reads the stress); the glued particles then
    // follow the platens' motion of this step.
    auto& p = sim.particles();
    const Vec3<S> g = sim.settings().gravity;
    if (glued_) {
      bottom_glue_.measure(p, g);
      top_glue_.measure(p, g);
    }
    changed_ = false;
    if (!finished() && segment_done()) {
      if (protocol_.segments[segment_].kind == SegmentKind::unload_to_stress) ++cycle_;
      start_segment(segment_ + 1);
      changed_ = true;
    } else if (!finished()) {
      top_.set_velocity(platen_velocity());
    }
    if (glued_)
      sim.add_boundary_work(bottom_glue_.move(p, g, bottom_.position() + bottom_.velocity() * dt, dt) +
                            top_glue_.move(p, g, top_.position() + top_.velocity() * dt, dt));
    top_.advance(dt);
    segment_time_ += dt;
  }

  Sim& sim_;
  Protocol protocol_;
  RigSettings<S> settings_;
  PlatenType bottom_, top_;
  bool glued_ = false;
  GluedLayer<S> bottom_glue_, top_glue_;
  S height0_ = 0, area0_ = 0;
  std::array<S, 2> axis_{};
  std::vector<Index> mantle_;
  std::vector<S> mantle_r0_;
  std::size_t segment_ = 0, cycle_ = 1;
  S segment_time_ = 0;
  S ramp_from_ = 0, ramp_to_ = 0;  // platen velocities at the ends of the segment's ramp
  bool changed_ = false;
  S run_dt_ = 0;  // (the step of the platens' runs)
};

}  // namespace bdem
