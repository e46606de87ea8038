#pragma once
// SingleBondDriver: drives one bond of any BondLaw through a prescribed
// history of (normal strain, total shear strain vector) and records, per
// step, stresses, state, damage, failure and energies. The same kernel the
// engine calls is called here, with the shear strain carried as the engine
// carries it: the trial elastic shear strain of a step is the previous
// corrected (after slip) value plus the increment of the prescribed total.
//
// Energies are per unit bond volume:
//   work      = sum over steps of the trapezoid 1/2 (s_a + s_b) . (e_b - e_a)
//               (normal stress times normal strain increment, shear stress
//               vector times total shear strain increment),
//   stored    = L::stored_energy_density after the step,
//   dissipated = work - stored.
// Two refinements keep the trapezoid honest on coarse steps; they evaluate
// the law on copies of the pre-step state (the kernel is pure) and change
// only the energy record, never the state, which always comes from one
// respond per step as in the engine:
//  * a step in which the normal stress changes sign is integrated in two
//    parts, split where it crosses zero (the unilateral law has different
//    stiffnesses on the two sides of the crossing);
//  * a step in which the bond breaks is integrated up to the breaking point
//    (found by bisection); the energy stored there is released (dissipated).
//  * a crack face that opens or closes inside a step is integrated over its
//    closed part only (found by bisection).
// Once the law reports a failure (mode, step, strains and the phase-pair
// index given by the user are kept) the bond is gone: stresses and stored
// energy are zero from that step on, unless the law keeps the pair as a
// crack face (BondStress::crack_face), which the driver goes on driving.
#include <bdem/core/error.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/laws/concepts.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace bdem {

template <class S>
struct StrainPoint {
  S normal = S(0);                        // eps_n, positive in tension
  Vec3<S> shear = Vec3<S>::Zero();        // prescribed total shear strain u_s / L0
};

template <BondLaw L>
struct BondStep {
  using S = typename L::Scalar;
  StrainPoint<S> prescribed;              // the step's target
  Vec3<S> shear_elastic = Vec3<S>::Zero();// shear strain after the law's correction
  BondStress<S> stress;                   // as returned by the law (zero once removed)
  typename L::State state{};
  S damage = S(0);
  S work = S(0), stored = S(0), dissipated = S(0);
  bool broken = false;                    // broken at or before this step
};

template <class S>
struct BondBreak {
  BondFailure mode = BondFailure::none;
  PairIndex phase = 0;                    // phase-pair index given to the driver
  std::size_t step = 0;                   // index of the step at which it broke
  StrainPoint<S> at;                      // prescribed strain at breakage
};

template <BondLaw L>
class SingleBondDriver {
public:
  using S = typename L::Scalar;
  using Params = typename L::Params;
  using State = typename L::State;

  // Validates the parameters (throws bdem::Error naming the field).
  explicit SingleBondDriver(const Params& params, PairIndex phase = 0,
                            std::string_view context = "SingleBondDriver")
      : params_(params), phase_(phase) {
    params_.validate(context);
  }

  // Applies one step to the prescribed total strain; returns its record.
  const BondStep<L>& step(const StrainPoint<S>& target) {
    BondStep<L>& r = last_;
    r.prescribed = target;
    if (!broken_ || faces_) {
      const State before = state_;
      const S d_normal = target.normal - total_.normal;
      const Vec3<S> d_shear = target.shear - total_.shear;
      BondStrain<S> e;
      e.normal = target.normal;
      e.shear = shear_el_ + d_shear;
      const BondStress<S> st = L::respond(params_, state_, e);
      const bool breaks = st.failure != BondFailure::none;
      if (breaks) {
        // Work up to the breaking point t* (last intact point of the step);
        // a pair kept as a crack face then goes on from the face's response.
        S lo = S(0), hi = S(1);
        BondStress<S> at = last_stress_;
        for (int it = 0; it < 60; ++it) {
          const S t = S(0.5) * (lo + hi);
          const BondStress<S> s = evaluate(before, t, d_normal, d_shear);
          if (s.failure == BondFailure::none) {
            lo = t;
            at = s;
          } else {
            hi = t;
          }
        }
        work_ += S(0.5) * (last_stress_.normal + at.normal) * lo * d_normal +
                 S(0.5) * (last_stress_.shear + at.shear).dot(lo * d_shear);
        if (st.crack_face)
          work_ += S(0.5) * (at.normal + st.normal) * (S(1) - lo) * d_normal +
                   S(0.5) * (at.shear + st.shear).dot((S(1) - lo) * d_shear);
      } else if (faces_ && (last_stress_.normal == S(0)) != (st.normal == S(0))) {
        // A crack face opens or closes inside the step: the work of the
        // closed part only (an open face carries nothing).
        const bool closing = last_stress_.normal == S(0);
        S lo = S(0), hi = S(1);
        for (int it = 0; it < 60; ++it) {
          const S t = S(0.5) * (lo + hi);
          const bool closed = evaluate(before, t, d_normal, d_shear).normal != S(0);
          (closed == closing ? hi : lo) = t;
        }
        if (closing) {
          work_ += S(0.5) * st.normal * (S(1) - hi) * d_normal + S(0.5) * st.shear.dot(d_shear);
        } else {
          const BondStress<S> at = evaluate(before, lo, d_normal, d_shear);
          work_ += S(0.5) * (last_stress_.normal + at.normal) * lo * d_normal +
                   S(0.5) * (last_stress_.shear + at.shear).dot(lo * d_shear);
        }
      } else if (last_stress_.normal * st.normal < S(0)) {
        // Normal stress reversal: split the normal work where it crosses zero.
        S lo = S(0), hi = S(1);
        const bool positive_first = last_stress_.normal > S(0);
        for (int it = 0; it < 60; ++it) {
          const S t = S(0.5) * (lo + hi);
          const S sn = evaluate(before, t, d_normal, d_shear).normal;
          ((sn > S(0)) == positive_first && sn != S(0) ? lo : hi) = t;
        }
        const S t0 = S(0.5) * (lo + hi);
        work_ += S(0.5) * last_stress_.normal * t0 * d_normal +
                 S(0.5) * st.normal * (S(1) - t0) * d_normal +
                 S(0.5) * (last_stress_.shear + st.shear).dot(d_shear);
      } else {
        work_ += S(0.5) * (last_stress_.normal + st.normal) * d_normal +
                 S(0.5) * (last_stress_.shear + st.shear).dot(d_shear);
      }
      if (breaks) {
        broken_ = true;
        faces_ = st.crack_face;
        brk_.mode = st.failure;
        brk_.phase = phase_;
        brk_.step = steps_;
        brk_.at = target;
      }
      if (breaks && !faces_) {
        shear_el_.setZero();
        last_stress_ = BondStress<S>{};
        last_stress_.failure = st.failure;
        last_stress_.damage = S(1);
        stored_ = S(0);
      } else {
        shear_el_ = e.shear;
        last_stress_ = st;
        stored_ = L::stored_energy_density(params_, state_, e);
      }
    } else {
      last_stress_ = BondStress<S>{};
      last_stress_.damage = S(1);
    }
    total_ = target;
    ++steps_;
    r.shear_elastic = shear_el_;
    r.stress = last_stress_;
    r.state = state_;
    r.damage = broken_ ? S(1) : S(L::damage(state_));
    r.work = work_;
    r.stored = stored_;
    r.dissipated = work_ - stored_;
    r.broken = broken_;
    return r;
  }

  const BondStep<L>& step(S normal, const Vec3<S>& shear = Vec3<S>::Zero()) {
    return step(StrainPoint<S>{normal, shear});
  }

  // Runs a whole history; one record per point.
  std::vector<BondStep<L>> run(std::span<const StrainPoint<S>> history) {
    std::vector<BondStep<L>> out;
    out.reserve(history.size());
    for (const auto& pt : history) out.push_back(step(pt));
    return out;
  }

  // Straight path from the current strain to `target` in n equal steps.
  std::vector<BondStep<L>> ramp(const StrainPoint<S>& target, std::size_t n) {
    require(n >= 1, "SingleBondDriver::ramp steps", n, "must be >= 1");
    std::vector<BondStep<L>> out;
    out.reserve(n);
    const StrainPoint<S> from = total_;
    for (std::size_t k = 1; k <= n; ++k) {
      const S t = S(k) / S(n);
      out.push_back(step(StrainPoint<S>{from.normal + t * (target.normal - from.normal),
                                        from.shear + t * (target.shear - from.shear)}));
    }
    return out;
  }

  const Params& params() const { return params_; }
  const State& state() const { return state_; }
  const StrainPoint<S>& strain() const { return total_; }
  const Vec3<S>& shear_elastic() const { return shear_el_; }
  const BondStress<S>& stress() const { return last_stress_; }
  S work() const { return work_; }
  S stored() const { return stored_; }
  S dissipated() const { return work_ - stored_; }
  bool broken() const { return broken_; }
  bool crack_face() const { return faces_; }
  const BondBreak<S>& breakage() const { return brk_; }
  std::size_t steps() const { return steps_; }
  PairIndex phase() const { return phase_; }

private:
  // The law's response at fraction t of the current step, from `before`.
  BondStress<S> evaluate(const State& before, S t, S d_normal, const Vec3<S>& d_shear) const {
    State copy = before;
    BondStrain<S> e;
    e.normal = total_.normal + t * d_normal;
    e.shear = shear_el_ + t * d_shear;
    return L::respond(params_, copy, e);
  }

  Params params_;
  PairIndex phase_;
  State state_{};
  StrainPoint<S> total_{};
  Vec3<S> shear_el_ = Vec3<S>::Zero();
  BondStress<S> last_stress_{};
  S work_ = S(0), stored_ = S(0);
  bool broken_ = false, faces_ = false;  // faces_: broken, its pair a crack face
  BondBreak<S> brk_{};
  std::size_t steps_ = 0;
  BondStep<L> last_{};
};

}  // namespace bdem
