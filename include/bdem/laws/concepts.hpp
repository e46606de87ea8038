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
#include <bdem/core/vector.hpp>

#include <concepts>
#include <cstdint>
#include <string_view>
#include <type_traits>

namespace bdem {

// Why a bond was removed (recorded with the broken bond).
enum class BondFailure : std::uint8_t { none = 0, tension = 1, shear = 2, mixed = 3 };

inline const char* to_string(BondFailure f) {
  switch (f) {
    case BondFailure::none: return "none";
    case BondFailure::tension: return "tension";
    case BondFailure::shear: return "shear";
    case BondFailure::mixed: return "mixed";
  }
  return "unknown";
}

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

template <class L>
concept BondLaw =
    requires { typename L::Scalar; typename L::Params; typename L::State; } &&
    std::floating_point<typename L::Scalar> && std::copyable<typename L::Params> &&
    std::default_initializable<typename L::Params> &&
    std::default_initializable<typename L::State> &&
    std::is_trivially_copyable_v<typename L::State> &&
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
