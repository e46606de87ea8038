#pragma once
// What a Simulation is made of (DESIGN.md, Shape): the model concept, the
// policies bundled in one struct, and the settings of a run, checked once
// at construction.
#include <bdem/core/error.hpp>
#include <bdem/engine/reorder.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/integrate/concepts.hpp>
#include <bdem/laws/concepts.hpp>
#include <bdem/search/concepts.hpp>

#include <cmath>
#include <concepts>
#include <cstdint>

namespace bdem {

template <class M>
concept SimulationModel =
    requires {
      typename M::Scalar;
      typename M::BondLaw;
      typename M::ContactLaw;
      typename M::NeighbourSearch;
      typename M::Integrator;
    } &&
    BondLaw<typename M::BondLaw> && ContactLaw<typename M::ContactLaw> &&
    NeighbourSearch<typename M::NeighbourSearch> && Integrator<typename M::Integrator> &&
    std::same_as<typename M::Scalar, typename M::BondLaw::Scalar> &&
    std::same_as<typename M::Scalar, typename M::ContactLaw::Scalar> &&
    std::same_as<typename M::Scalar, typename M::NeighbourSearch::Scalar> &&
    std::same_as<typename M::Scalar, typename M::Integrator::Scalar>;

// How bond and contact forces reach the particles.
enum class ForceScheme : std::uint8_t {
  automatic = 0,  // direct on one thread; with more threads gather, owned or one thread
                  // (direct), whichever runs faster (parallel/force_pass.hpp, SchemeTrial)
  direct = 1,     // always one thread, scatter into the particle arrays
  gather = 2,     // two-pass (per-interaction arrays, per-particle sums), any thread count
  owned = 3,      // each thread scatters into the particles it owns; bonds across owners
                  // are evaluated first and handed over (a team; one thread: direct)
};

template <class S>
struct SimulationSettings {
  S local_damping = S(0);             // Cundall alpha_d in [0, 1)
  Vec3<S> gravity = Vec3<S>::Zero();
  S verlet_skin = S(0);               // 0: 0.1 x the smallest radius
  S time_step_safety = S(0.3);        // dt = safety x critical estimate
  S mass_scaling = S(1);              // density (mass and inertia) factor
  // Reorder the particles along `curve` at a neighbour rebuild once some
  // particle moved more than this since the last reorder (0: never; every
  // boundary must then handle reordering, see Simulation::Boundary).
  S reorder_distance = S(0);
  SpaceFillingCurve curve = SpaceFillingCurve::hilbert;
  ForceScheme force_scheme = ForceScheme::automatic;
  // The owned pass of a team moves its split of the bonds between threads
  // towards equal times, from the threads' measured times (a slower core,
  // the ghost bonds); the split changes no result. false: the split by
  // particle blocks only (docs/PERFORMANCE.md, section 2.12).
  bool team_rebalance = true;
  // Quasi-static tools (docs/PERFORMANCE.md, "Fewer steps"):
  // time_step_target > 0: per-particle mass scaling ("density scaling") at
  // the first time-step choice: every particle whose own critical step
  // (with the stiffness of its bonds, contacts and boundaries then) is
  // below time_step_target / time_step_safety gets its mass and inertia
  // multiplied so that it reaches it; the others keep theirs. Fewer steps
  // than uniform mass_scaling for the same dt, with less added inertia
  // (added_mass_fraction() says how much).
  S time_step_target = S(0);
  // adaptive_time_step: the estimate also counts every unbonded candidate
  // within the skin as a contact (so contacts that form before the next
  // rebuild are covered), and it is renewed after steps that break bonds
  // (at most every time_step_interval steps) as well as at rebuilds.
  bool adaptive_time_step = false;
  std::uint64_t time_step_interval = 100;
  // Doubles per vector lane set in the bond kernel (parallel/bond_batch.hpp):
  // 0 the widest this machine runs, 1 scalar, 2 SSE2, 4 AVX, 8 AVX-512F.
  // Results do not depend on it (bit for bit).
  unsigned vector_width = 0;

  void validate() const {
    require(std::isfinite(local_damping) && local_damping >= S(0) && local_damping < S(1),
            "local_damping", local_damping, "must lie in [0, 1)");
    for (int k = 0; k < 3; ++k) require_finite(gravity[k], "gravity");
    require_non_negative(verlet_skin, "verlet_skin");
    require(std::isfinite(time_step_safety) && time_step_safety > S(0) && time_step_safety <= S(1),
            "time_step_safety", time_step_safety, "must lie in (0, 1]");
    require_positive(mass_scaling, "mass_scaling");
    require_non_negative(reorder_distance, "reorder_distance");
    require(curve == SpaceFillingCurve::morton || curve == SpaceFillingCurve::hilbert, "curve",
            int(curve), "must be morton (0) or hilbert (1)");
    require_non_negative(time_step_target, "time_step_target");
    require(time_step_interval > 0, "time_step_interval", time_step_interval, "must be >= 1");
    require(vector_width == 0 || vector_width == 1 || vector_width == 2 || vector_width == 4 ||
                vector_width == 8,
            "vector_width", vector_width, "must be 0 (widest), 1, 2, 4 or 8");
    require(force_scheme == ForceScheme::automatic || force_scheme == ForceScheme::direct ||
                force_scheme == ForceScheme::gather || force_scheme == ForceScheme::owned,
            "force_scheme", int(force_scheme),
            "must be automatic (0), direct (1), gather (2) or owned (3)");
  }
};

}  // namespace bdem
