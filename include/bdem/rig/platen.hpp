#pragma once
// Rigid platen (MODEL.md 4): an infinite plane normal to the z axis that
// pushes on the particles through the model's contact law with its own
// parameters (platen friction is a named input: it changes the measured
// curve and the failure mode). The platen moves at a prescribed velocity;
// it records the force it exerts, the work it does on the sample and the
// elastic energy of its contacts. Each particle's shear displacement on
// the platen is kept while it touches and reset when it leaves. The scan
// knows nothing of threads: an executor that runs a step on a team calls
// it in runs of particles (prepare, scan, finish), one per thread.
// Given a bound on the particles' motion (Simulation::motion()), it scans
// only the particles that were within a band of it at its last full scan,
// until the platen's and the particles' moves could have closed the band:
// the same touches in the same order, so the same bits.
// GluedLayer (below): the particles glued to a platen for a direct tension
// test.
#include <bdem/parallel/pair_kinematics.hpp>
#include <bdem/parallel/threads.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/laws/concepts.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace bdem {

template <ContactLaw Law>
class Platen {
public:
  using S = typename Law::Scalar;

  // `facing` = +1: the platen is below the sample (pushes towards +z);
  // -1: above it (pushes towards -z).
  Platen(S z, int facing, typename Law::Params params) : z_(z), facing_(facing), params_(params) {
    require(facing == 1 || facing == -1, "platen facing", facing, "must be +1 (bottom) or -1 (top)");
    params_.validate("platen contact");
  }

  S position() const { return z_; }
  // The band of the list of near particles (see above): particles whose gap
  // to the platen is under `band` at a full scan are scanned until the
  // platen and the particles have moved 0.9 band between them. 0 (the
  // default): every particle at every step. The rig sets its sample's mean
  // radius.
  void set_near_band(S band) {
    require(band >= S(0), "platen near band", band, "must be >= 0");
    band_ = band;
    near_valid_ = false;
  }
  S velocity() const { return velocity_; }
  void set_velocity(S v) { velocity_ = v; }
  // Axial force the platen exerts on the sample (positive: pushing).
  S force() const { return force_; }
  S stored_energy() const { return stored_; }
  std::size_t touching() const { return touching_; }
  const typename Law::Params& params() const { return params_; }

  // Forces on the particles at the current positions; returns the work
  // done on the sample and the energy dissipated by sliding over `dt`
  // (platen displacement of this step: velocity * dt). `motion`: how far
  // the particles may have moved (the default: unknown, every particle is
  // scanned).
  std::pair<S, S> apply(ParticleStore<S>& p, S dt, MotionBound<S> motion = unknown_motion()) {
    // Fixed blocks (a sample below `block` particles is one block, summed in
    // particle order), one part each; block sums added in order (finish):
    // the bits of any cut into runs.
    const std::size_t n = p.size(), blocks = block_count(n, block);
    prepare(n, blocks, motion);
    for (std::size_t k = 0; k < blocks; ++k) scan(p, dt, k, k * block, std::min(n, (k + 1) * block));
    return finish();
  }

  // The same in parts over ascending runs of particles (what apply() does
  // with its blocks): prepare(n, parts), then scan(p, dt, part, k0, k1) for
  // each run [k0, k1) (forces on those particles only; runs may be scanned
  // at once), then finish(): sums in particle order within each fixed
  // block, then over the blocks, however the runs are cut, so the same bits
  // as apply().
  void prepare(std::size_t n, std::size_t parts, MotionBound<S> motion = unknown_motion()) {
    resize_history(n);
    parts_.resize(parts);
    for (auto& part : parts_) part.clear();
    // The list of near particles holds while no particle can have crossed
    // the band since it was made (a tenth of the band spare for round-off).
    const S moved = motion.moved - near_motion_.moved;
    full_scan_ = !(near_valid_ && motion.epoch == near_motion_.epoch && moved >= S(0) &&
                   moved + std::abs(z_ - near_z_) < S(0.9) * band_);
    if (!full_scan_) return;
    near_valid_ = false;
    if (!(motion.moved < std::numeric_limits<S>::infinity()) || !(band_ > S(0)))
      return;  // (no list without a bound or a band)
    near_motion_ = motion;
    near_z_ = z_;
    near_parts_.resize(parts);
    for (auto& part : near_parts_) part.clear();
    collect_ = true;
  }
  void scan(ParticleStore<S>& p, S dt, std::size_t part, std::size_t k0, std::size_t k1) {
    std::vector<Touch>& list = parts_[part];
    Touch t;
    if (!full_scan_) {
      for (auto it = std::lower_bound(near_.begin(), near_.end(), Index(k0));
           it != near_.end() && *it < k1; ++it)
        if (touch(p, dt, *it, gap(p, *it), t)) list.push_back(t);
      return;
    }
    for (std::size_t k = k0; k < k1; ++k) {
      const S g = gap(p, k);
      if (collect_ && g < band_) near_parts_[part].push_back(Index(k));
      if (touch(p, dt, k, g, t)) list.push_back(t);
    }
  }
  std::pair<S, S> finish() {
    const std::size_t n = touching_flag_.size(), blocks = block_count(n, block);
    S force = 0, stored = 0, slip = 0, work = 0;
    std::size_t touching = 0, part = 0, at = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t end = std::min(n, (b + 1) * block);
      S block_sums[4] = {0, 0, 0, 0};
      for (; part < parts_.size(); ++part, at = 0) {
        const std::vector<Touch>& list = parts_[part];
        for (; at < list.size() && list[at].k < end; ++at) {
          block_sums[0] += list[at].normal;
          block_sums[1] += list[at].stored;
          block_sums[2] += list[at].slip;
          block_sums[3] += list[at].work;
          ++touching;
        }
        if (at < list.size()) break;  // the rest is in later blocks
      }
      force += block_sums[0];
      stored += block_sums[1];
      slip += block_sums[2];
      work += block_sums[3];
    }
    force_ = force;
    stored_ = stored;
    touching_ = touching;
    if (collect_) {  // (the parts are ascending runs: their lists in order)
      near_.clear();
      for (const auto& part : near_parts_) near_.insert(near_.end(), part.begin(), part.end());
      near_valid_ = true;
      collect_ = false;
    }
    return {work, slip};
  }

  // Particles the last full scan found within the band (tests, diagnostics);
  // 0 while no list is kept.
  std::size_t near_particles() const { return near_valid_ ? near_.size() : 0; }

  // Normal stiffness the platen adds to each touching particle (time step).
  void add_stiffness(const ParticleStore<S>& p, std::vector<S>& k) const {
    for (std::size_t q = 0; q < p.size(); ++q) {
      const S gap = this->gap(p, q);
      // Particles about to touch count too: a load step must not outrun them.
      const S overlap = std::max(-gap, S(1e-3) * p.radius[q]);
      if (gap < p.radius[q]) k[q] += Law::normal_stiffness(params_, {overlap, p.radius[q], S(0), p.mass[q]});
    }
  }

  void advance(S dt) { z_ += velocity_ * dt; }

  // Follows a particle reordering (new index k = old order[k]).
  void permute(const std::vector<Index>& order) {
    near_valid_ = false;
    if (shear_.size() != order.size()) return;  // not applied yet
    auto s = shear_;
    auto t = touching_flag_;
    for (std::size_t k = 0; k < order.size(); ++k) {
      shear_[k] = s[order[k]];
      touching_flag_[k] = t[order[k]];
    }
  }

  // Checkpoints (io/checkpoint.hpp): position, motion, last measurements
  // and the per-particle shear history on the platen.
  template <class Archive>
  void checkpoint(Archive& ar) {
    ar.expect(facing_, "platen facing");
    ar(z_); ar(velocity_); ar(force_); ar(stored_); ar(touching_);
    ar(shear_); ar(touching_flag_);
    if constexpr (Archive::loading) {
      if (shear_.size() != touching_flag_.size()) ar.fail("corrupt: platen history columns disagree");
      near_valid_ = false;
    }
  }

private:
  static constexpr std::size_t block = 65536;

  static MotionBound<S> unknown_motion() { return {std::numeric_limits<S>::infinity(), 0}; }

  void resize_history(std::size_t n) {
    if (shear_.size() != n) {
      shear_.assign(n, Vec3<S>::Zero());
      touching_flag_.assign(n, 0);
      near_valid_ = false;
    }
  }

  // The particle's gap to the platen (negative: it touches).
  S gap(const ParticleStore<S>& p, std::size_t k) const {
    return S(facing_) * (p.position[k].z() - z_) - p.radius[k];
  }

  // What one touching particle adds to the platen's sums.
  struct Touch {
    std::size_t k = 0;
    S normal = 0, stored = 0, slip = 0, work = 0;
  };

  // Particle k: if it touches, its force and torque, and its part of the
  // sums in t.
  bool touch(ParticleStore<S>& p, S dt, std::size_t k, S gap, Touch& t) {
    // Most particles are far from the platen: the scan reads z and r only
    // and writes nothing for them (a shear displacement is reset once, when
    // its particle leaves).
    if (gap >= S(0)) {
      if (touching_flag_[k]) [[unlikely]] {
        shear_[k].setZero();
        touching_flag_[k] = 0;
      }
      return false;
    }
    const Vec3<S> n(0, 0, S(facing_));  // from the platen into the sample
    const Vec3<S> wall_velocity(0, 0, velocity_);
    touching_flag_[k] = 1;
    const S overlap = -gap;
    const Vec3<S> arm = -(p.radius[k] - S(0.5) * overlap) * n;  // contact point - centre
    PairFrame<S> f;
    f.normal = n;
    f.distance = p.radius[k] - overlap;
    f.arm_i = Vec3<S>::Zero();
    f.arm_j = arm;
    f.relative_velocity = p.velocity[k] + p.spin[k].cross(arm) - wall_velocity;
    advance_shear_displacement(shear_[k], f, Vec3<S>(Vec3<S>::Zero()), p.spin[k], dt);
    const ContactGeometry<S> g{overlap, p.radius[k], -f.relative_velocity.dot(n), p.mass[k]};
    const ContactForce<S> cf = Law::respond(params_, g, shear_[k]);
    const Vec3<S> fk = cf.normal * n + cf.tangential;
    p.force[k] += fk;
    p.torque[k] += arm.cross(fk);
    t = {k, cf.normal, cf.stored_energy, cf.slip_work, fk.dot(wall_velocity) * dt};
    return true;
  }

  S z_;
  int facing_;
  typename Law::Params params_;
  S velocity_ = S(0);
  S force_ = S(0), stored_ = S(0);
  std::size_t touching_ = 0;
  std::vector<Vec3<S>> shear_;
  std::vector<std::uint8_t> touching_flag_;  // touching at the last apply
  std::vector<std::vector<Touch>> parts_;  // scan()'s touching particles, one list per part
  // The near particles: gap < band_ at the full scan that made the list,
  // with the platen at near_z_ and the particles' motion near_motion_.
  std::vector<Index> near_;
  std::vector<std::vector<Index>> near_parts_;  // (a full scan's, per part)
  bool near_valid_ = false, full_scan_ = true, collect_ = false;
  S near_z_ = S(0), band_ = S(0);
  MotionBound<S> near_motion_{};
};

// The particles glued to a platen (a direct tension test: the platens of
// the rig are glued to the end faces, rig/compression_rig.hpp): those whose
// surface lies within `depth` of the platen when glued. Each step, after
// every other force on them is known and before the integration:
//  * measure() sums the force the platen exerts on each of them to keep it
//    on its path, R = -(F + m g) (F: the forces of bonds, contacts and the
//    platen's contact on it; with R its resultant is zero), along the
//    platen's facing (force(): positive pushing, negative pulling);
//  * move() sets its force to -m g, its torque and spin to zero and its
//    velocity to (target - x) / dt, so that the leapfrog moves it to its
//    target (to round-off): its glued position (x0, y0, z0) shifted by the
//    platen's displacement since the gluing, without rotation. It returns
//    the platen's work on the glued particles over the step: the
//    reactions' work R . v dt and the kinetic energy the imposed velocities
//    add (a velocity jump when the platen changes speed).
template <class S>
class GluedLayer {
public:
  // Glues the particles whose surface lies within `depth` of the platen at
  // z (`facing` as Platen's: +1 below the sample, -1 above it).
  void glue(const ParticleStore<S>& p, S z, int facing, S depth) {
    require(facing == 1 || facing == -1, "glued layer facing", facing, "must be +1 (bottom) or -1 (top)");
    require_non_negative(depth, "glued layer depth");
    facing_ = facing;
    index_.clear();
    offset_.clear();
    for (std::size_t k = 0; k < p.size(); ++k)
      if (S(facing) * (p.position[k].z() - z) - p.radius[k] <= depth) {
        index_.push_back(Index(k));
        offset_.push_back(p.position[k] - Vec3<S>(0, 0, z));
      }
  }

  const std::vector<Index>& particles() const { return index_; }
  std::size_t size() const { return index_.size(); }
  bool contains(Index k) const { return std::binary_search(index_.begin(), index_.end(), k); }
  // Where glued particle m (of particles()) belongs with the platen at z.
  Vec3<S> target(std::size_t m, S z) const { return offset_[m] + Vec3<S>(0, 0, z); }
  // The reactions' axial sum at the last measure() (positive: pushing).
  S force() const { return force_; }

  S measure(const ParticleStore<S>& p, const Vec3<S>& gravity) {
    S axial = 0;
    for (const Index k : index_) axial -= S(facing_) * (p.force[k] + p.mass[k] * gravity).z();
    force_ = axial;
    return axial;
  }
  S move(ParticleStore<S>& p, const Vec3<S>& gravity, S z_next, S dt) {
    S work = 0;
    for (std::size_t m = 0; m < index_.size(); ++m) {
      const Index k = index_[m];
      const Vec3<S> weight = p.mass[k] * gravity;
      const Vec3<S> reaction = -(p.force[k] + weight);
      const Vec3<S> v = (target(m, z_next) - p.position[k]) / dt;
      work += reaction.dot(v) * dt +
              S(0.5) * (p.mass[k] * (v.squaredNorm() - p.velocity[k].squaredNorm()) -
                        p.inertia[k] * p.spin[k].squaredNorm());
      p.force[k] = -weight;  // (the integrator adds m g: a resultant of exactly zero)
      p.torque[k].setZero();
      p.spin[k].setZero();
      p.velocity[k] = v;
    }
    return work;
  }

  // Checkpoints (io/checkpoint.hpp).
  template <class Archive>
  void checkpoint(Archive& ar) {
    ar.expect(facing_, "glued layer facing");
    ar(index_); ar(offset_); ar(force_);
    if constexpr (Archive::loading)
      if (index_.size() != offset_.size()) ar.fail("corrupt: glued layer columns disagree");
  }

private:
  int facing_ = 1;
  std::vector<Index> index_;     // ascending
  std::vector<Vec3<S>> offset_;  // glued position - (0, 0, platen z) at the gluing
  S force_ = S(0);
};

}  // namespace bdem
