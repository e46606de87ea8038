#pragma once
// Rigid platen (MODEL.md 4): an infinite plane normal to the z axis that
// pushes on the particles through the model's contact law with its own
// parameters (platen friction is a named input: it changes the measured
// curve and the failure mode). The platen moves at a prescribed velocity;
// it records the force it exerts, the work it does on the sample and the
// elastic energy of its contacts. Each particle's shear displacement on
// the platen is kept while it touches and reset when it leaves.
#include <bdem/core/pair_kinematics.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/laws/concepts.hpp>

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
  S velocity() const { return velocity_; }
  void set_velocity(S v) { velocity_ = v; }
  // Axial force the platen exerts on the sample (positive: pushing).
  S force() const { return force_; }
  S stored_energy() const { return stored_; }
  std::size_t touching() const { return touching_; }
  const typename Law::Params& params() const { return params_; }

  // Forces on the particles at the current positions; returns the work
  // done on the sample and the energy dissipated by sliding over `dt`
  // (platen displacement of this step: velocity * dt).
  std::pair<S, S> apply(ParticleStore<S>& p, S dt) {
    if (shear_.size() != p.size()) shear_.assign(p.size(), Vec3<S>::Zero());
    const Vec3<S> n(0, 0, S(facing_));  // from the platen into the sample
    const Vec3<S> wall_velocity(0, 0, velocity_);
    S force = 0, stored = 0, slip = 0, work = 0;
    std::size_t touching = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const S gap = S(facing_) * (p.position[k].z() - z_) - p.radius[k];
      if (gap >= S(0)) {
        shear_[k].setZero();
        continue;
      }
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
      force += cf.normal;
      stored += cf.stored_energy;
      slip += cf.slip_work;
      work += fk.dot(wall_velocity) * dt;
      ++touching;
    }
    force_ = force;
    stored_ = stored;
    touching_ = touching;
    return {work, slip};
  }

  // Normal stiffness the platen adds to each touching particle (time step).
  void add_stiffness(const ParticleStore<S>& p, std::vector<S>& k) const {
    for (std::size_t q = 0; q < p.size(); ++q) {
      const S gap = S(facing_) * (p.position[q].z() - z_) - p.radius[q];
      // Particles about to touch count too: a load step must not outrun them.
      const S overlap = std::max(-gap, S(1e-3) * p.radius[q]);
      if (gap < p.radius[q]) k[q] += Law::normal_stiffness(params_, {overlap, p.radius[q], S(0), p.mass[q]});
    }
  }

  void advance(S dt) { z_ += velocity_ * dt; }

private:
  S z_;
  int facing_;
  typename Law::Params params_;
  S velocity_ = S(0);
  S force_ = S(0), stored_ = S(0);
  std::size_t touching_ = 0;
  std::vector<Vec3<S>> shear_;
};

}  // namespace bdem
