#pragma once
// The contact pass (MODEL.md 2.4): the candidates without an intact bond
// (the active list, in candidate order), and every active candidate's
// contact law over a range of that list. A contact writes its energies to
// its own slots, summed in list order afterwards, however and whenever
// each was evaluated.
#include <bdem/core/contacts.hpp>
#include <bdem/parallel/pair_kinematics.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/engine/force_rows.hpp>
#include <bdem/engine/ledger.hpp>
#include <bdem/laws/concepts.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bdem {

template <class ContactLaw>
class ContactPass {
public:
  using S = typename ContactLaw::Scalar;
  using Params = typename ContactLaw::Params;

  ContactPass() = default;
  explicit ContactPass(std::vector<Params> params) : params_(std::move(params)) {}
  const std::vector<Params>& params() const { return params_; }

  // The candidates changed (a rebuild, a reordering).
  void invalidate() { valid_ = false; }
  // Candidate c of C was freed from its bond (ContactStore::release_bond):
  // it joins the active list where refresh() would put it (the list stays
  // in candidate order), without a rebuild; version() changes.
  template <class PairOf>
  void activate(const ContactStore<S>& C, std::size_t c, const PairOf& pair_of) {
    if (!valid_ || c >= C.size()) return;  // (a stale list: refresh() rebuilds it)
    const auto at = std::lower_bound(active_.begin(), active_.end(), Index(c));
    if (at != active_.end() && *at == Index(c)) return;
    active_.insert(at, Index(c));
    pair_[c] = pair_of(C.i[c], C.j[c]);
    ++version_;
  }
  // The active list of C, rebuilt if it is stale (pair_of(a, b): the phase
  // pair of two particles); the slots for C's candidates. Returns whether
  // the list was rebuilt (version() then changed).
  template <class PairOf>
  bool refresh(const ContactStore<S>& C, const PairOf& pair_of) {
    energy_.resize(2 * C.size());
    if (valid_) return false;
    active_.clear();
    pair_.resize(C.size());
    for (std::size_t c = 0; c < C.size(); ++c) {
      if (C.bonded[c]) continue;
      active_.push_back(Index(c));
      pair_[c] = pair_of(C.i[c], C.j[c]);
    }
    valid_ = true;
    ++version_;
    return true;
  }
  const std::vector<Index>& active() const { return active_; }
  // Counts the rebuilds of the active list (for what is derived from it).
  std::uint64_t version() const { return version_; }

  // Contacts list[a0 .. a1) (candidate indices of C) over the step dt;
  // each writes its stored energy and slip work to its own slot (summed in
  // list order afterwards) and its force to both particles (Direct) or to
  // its rows in `to`.
  template <bool Direct>
  BDEM_FLATTEN void block(ParticleStore<S>& P, ContactStore<S>& C, S dt, const Index* list,
                          std::size_t a0, std::size_t a1, const ForceRows<S>& to = {}) {
    const Vec3<S>* const x = P.position.data();
    const Vec3<S>* const v = P.velocity.data();
    const Vec3<S>* const w = P.spin.data();
    const S* const radius = P.radius.data();
    const S* const mass = P.mass.data();
    Vec3<S>* const force = P.force.data();
    Vec3<S>* const torque = P.torque.data();
    const Index* const ci = C.i.data();
    const Index* const cj = C.j.data();
    Vec3<S>* const shear = C.shear_displacement.data();
    std::uint8_t* const touching = C.touching.data();
    S* const normal_force = C.normal_force.data();
    if (C.reference_overlap.size() != C.size()) C.reference_overlap.resize(C.size(), S(0));
    const S* const reference = C.reference_overlap.data();
    const Index* const active = list;
    S* const energy = energy_.data();
    const PairIndex* const pair = pair_.data();
    Vec3<S>* const out_f = to.force;
    Vec3<S>* const out_ti = to.torque_i;
    Vec3<S>* const out_tj = to.torque_j;
    for (std::size_t a = a0; a < a1; ++a) {
      const std::size_t c = active[a];
      energy[2 * c] = S(0);
      energy[2 * c + 1] = S(0);
      const Index i = ci[c], j = cj[c];
      const S ri = radius[i], rj = radius[j];
      const Vec3<S> d = x[j] - x[i];
      // A crushed pair pushes only beyond its reference overlap.
      const S reach = ri + rj - reference[c];
      if (d.squaredNorm() >= reach * reach) {
        if (touching[c]) {
          touching[c] = 0;
          shear[c].setZero();
          normal_force[c] = S(0);
        }
        continue;
      }
      const S dist = d.norm();
      const S overlap = reach - dist;
      // Contact point in the middle of the geometric overlap.
      const S fraction_i = (ri - S(0.5) * (ri + rj - dist)) / dist;
      const PairFrame<S> f = pair_frame(x[i], x[j], v[i], v[j], w[i], w[j], fraction_i);
      Vec3<S>& u_s = shear[c];
      advance_shear_displacement(u_s, f, w[i], w[j], dt);
      const S mi = mass[i], mj = mass[j];
      const ContactGeometry<S> g{overlap, ri * rj / (ri + rj), -f.relative_velocity.dot(f.normal),
                                 mi * mj / (mi + mj)};
      const ContactForce<S> cf = ContactLaw::respond(params_[pair[c]], g, u_s);
      const Vec3<S> force_j = cf.normal * f.normal + cf.tangential;
      if constexpr (Direct) {
        force[j] += force_j;
        force[i] -= force_j;
        torque[j] += f.arm_j.cross(force_j);
        torque[i] -= f.arm_i.cross(force_j);
      } else {
        out_f[c] = force_j;
        out_tj[c] = f.arm_j.cross(force_j);
        out_ti[c] = f.arm_i.cross(force_j);
      }
      touching[c] = 1;
      normal_force[c] = cf.normal;
      energy[2 * c] = cf.stored_energy;
      energy[2 * c + 1] = cf.slip_work;
    }
  }

  // The energies of the active contacts into the books: stored (of this
  // step) and slip work (added), summed in candidate order.
  void sum_energy(EnergyLedger<S>& ledger) const {
    S stored = 0, slip = 0;
    for (const Index c : active_) {
      stored += energy_[2 * c];
      slip += energy_[2 * c + 1];
    }
    ledger.contact_stored = stored;
    ledger.friction_dissipated += slip;
  }

private:
  std::vector<Params> params_;
  std::vector<Index> active_;
  std::vector<PairIndex> pair_;
  std::vector<S> energy_;  // (stored, slip) per candidate
  bool valid_ = false;
  std::uint64_t version_ = 0;
};

}  // namespace bdem
