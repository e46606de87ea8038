#pragma once
// Contracts of the bond-law and contact-law policies (DESIGN.md, Shape).
//
// A bond law is Params (per phase pair) + State (per bond: history) + one
// pure kernel `respond`. The same kernel runs in the engine, in the
// single-bond driver, in tests and in micro-benchmarks.
//
// Sign conventions (MODEL.md 2.2):
//  * BondStrain::normal is eps_n = (|d| - L0) / L0, positive in tension.
//  * BondStrain::shear is the elastic shear strain vector u_s / L0, tangent
//    to n, where u_s is the displacement of j relative to i at the contact
//    point. The engine passes the trial value (previous value + increment);
//    the law writes back the corrected value (after slip).
//  * BondStress::normal is sigma_n, positive in tension; BondStress::shear
//    is the shear stress vector tau, parallel to the strain it resists.
//    The force on particle j is -A (sigma_n n + tau), on i the opposite.
//
// Besides the kernel a law may provide four hooks, each named by a concept
// below so that a law that half-provides one fails to compile instead of
// going silently wrong: a state with a direction (DirectionalState), a
// state split into hot and cold parts (SplitLawState), bending and
// twisting moments (MomentBondLaw) and a vector path (BondLawLanesFor).
#include <bdem/core/law_state.hpp>
#include <bdem/core/vector.hpp>

#include <concepts>
#include <string_view>
#include <type_traits>
#include <vector>

namespace bdem {

template <class S>
struct BondStrain {
  S normal = S(0);
  Vec3<S> shear = Vec3<S>::Zero();
};

template <class S>
struct BondStress {
  S normal = S(0);
  Vec3<S> shear = Vec3<S>::Zero();
  S damage = S(0);                          // scalar damage for output, in [0, 1]
  BondFailure failure = BondFailure::none;  // != none: the bond broke now (recorded) ...
  bool crack_face = false;                  // ... and its pair stays as a crack face
                                            // (kept in the store), else it is removed
};

// --- Hooks 1 and 2: a state with a direction (DirectionalState), a state in
// a hot and a cold part (SplitLawState): core/law_state.hpp, below the
// laws, since the bond store that keeps the states reads them.

// --- Hook 3: bending and twisting moments ------------------------------------------
// The rotation of j relative to i over one step, as strains of the bond's
// outer fibre (radius R of its circular section, MODEL.md 2.2):
//   bending = (R / L0) ((w_j - w_i) dt)_perp,   twist = (R / L0) (w_j - w_i) . n dt,
// and what the law needs to carry a bending history with the pair: the
// current normal and the pair's turn about it, (w_i + w_j) . n dt / 2 (as
// the engine carries the shear displacement, parallel/pair_kinematics.hpp).
template <class S>
struct BondRotation {
  Vec3<S> normal = Vec3<S>::Zero();
  S turn = S(0);
  Vec3<S> bending = Vec3<S>::Zero();
  S twist = S(0);
};

// A law with moments returns, with the stresses of its forces, the outer
// fibre stresses of its moments: bending (parallel to the bending strain
// it resists) and twist. The engine turns them into the moments on j,
//   M_j = -(I / R) bending - (J / R) twist n,   I = pi R^4 / 4, J = 2 I,
// and on i the opposite. Stresses, not moments, so that the law needs no
// geometry and a strength criterion reads them as they are (the largest
// normal stress of the section is sigma_n + |bending|).
template <class S>
struct BondStressWithMoments : BondStress<S> {
  Vec3<S> bending = Vec3<S>::Zero();
  S twist = S(0);
};

// A law that has a respond taking a rotation must return the moments: one
// whose four-argument respond returned anything else would lose them.
template <class L>
concept RespondsToRotation =
    requires(const typename L::Params& p, typename L::State& s, BondStrain<typename L::Scalar>& e,
             const BondRotation<typename L::Scalar>& r) { L::respond(p, s, e, r); };
template <class L>
concept MomentKernel =
    requires(const typename L::Params& p, typename L::State& s, BondStrain<typename L::Scalar>& e,
             const BondRotation<typename L::Scalar>& r) {
      { L::respond(p, s, e, r) } -> std::same_as<BondStressWithMoments<typename L::Scalar>>;
    };

template <class L>
concept BondLaw =
    requires { typename L::Scalar; typename L::Params; typename L::State; } &&
    std::floating_point<typename L::Scalar> && std::copyable<typename L::Params> &&
    std::default_initializable<typename L::Params> &&
    std::default_initializable<typename L::State> &&
    std::is_trivially_copyable_v<typename L::State> &&
    LawStateDirection<typename L::State> && LawStateLayout<typename L::State> &&
    (!RespondsToRotation<L> || MomentKernel<L>) &&
    requires(const typename L::Params& p, typename L::State& s, const typename L::State& cs,
             BondStrain<typename L::Scalar>& e, const BondStrain<typename L::Scalar>& ce,
             std::string_view context) {
      { L::respond(p, s, e) } -> std::same_as<BondStress<typename L::Scalar>>;
      // Moduli give the bond stiffnesses k = E A / L0 (time step, output).
      { L::normal_modulus(p) } -> std::convertible_to<typename L::Scalar>;
      { L::shear_modulus(p) } -> std::convertible_to<typename L::Scalar>;
      // Recoverable (elastic) energy per unit bond volume at strain e.
      { L::stored_energy_density(p, cs, ce) } -> std::convertible_to<typename L::Scalar>;
      // Scalar damage in [0, 1] of a state, for output.
      { L::damage(cs) } -> std::convertible_to<typename L::Scalar>;
      // Throws bdem::Error naming `context` and the parameter out of range.
      p.validate(context);
    };

// A law with moments: the engine calls its four-argument respond (its
// three-argument one stays for drivers without rotations: none over the
// step) and adds the moments to the torques.
template <class L>
concept MomentBondLaw = BondLaw<L> && MomentKernel<L>;

// --- Hook 4: a vector path ---------------------------------------------------------
// A specialisation of BondLawLanes<L> (parallel/bond_batch.hpp) evaluates the
// law's common case in vector lanes; the primary template says
// `vector_path = false`. What the bond pass needs of it:
template <class Lanes, class L>
concept BondLawLanesFor =
    requires(const std::vector<typename L::Params>& params, unsigned width,
             const typename Lanes::Table& table) {
      typename Lanes::Table;
      typename Lanes::Kernel;
      { Lanes::vector_path } -> std::same_as<const bool&>;
      { Lanes::table(params) } -> std::same_as<typename Lanes::Table>;
      { Lanes::kernel(width, table) } -> std::same_as<typename Lanes::Kernel>;
    } && std::is_pointer_v<typename Lanes::Kernel> &&
    // (the lanes write no moments)
    !(Lanes::vector_path && MomentKernel<L>);

// Geometry and kinematics of one overlapping, non-bonded pair.
template <class S>
struct ContactGeometry {
  S overlap = S(0);           // r_i + r_j - |d| (> 0 when touching)
  S effective_radius = S(0);  // r_i r_j / (r_i + r_j); a wall: r_i
  S approach_rate = S(0);     // d(overlap)/dt
  S effective_mass = S(0);    // m_i m_j / (m_i + m_j); a wall: m_i
};

// Force on particle j (a wall contact: on the particle), and energies.
template <class S>
struct ContactForce {
  S normal = S(0);                              // repulsive magnitude >= 0
  Vec3<S> tangential = Vec3<S>::Zero();         // tangential force on j
  S stored_energy = S(0);                       // elastic energy in the contact
  S slip_work = S(0);                           // energy dissipated by sliding this step
};

template <class L>
concept ContactLaw =
    requires { typename L::Scalar; typename L::Params; } &&
    std::floating_point<typename L::Scalar> && std::copyable<typename L::Params> &&
    std::default_initializable<typename L::Params> &&
    requires(const typename L::Params& p, const ContactGeometry<typename L::Scalar>& g,
             Vec3<typename L::Scalar>& shear_displacement, std::string_view context) {
      // shear_displacement: in: trial tangential displacement of j relative
      // to i; out: corrected after Coulomb slip.
      { L::respond(p, g, shear_displacement) } -> std::same_as<ContactForce<typename L::Scalar>>;
      { L::normal_stiffness(p, g) } -> std::convertible_to<typename L::Scalar>;
      p.validate(context);
    };

}  // namespace bdem
