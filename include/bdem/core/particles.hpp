#pragma once
// Structure-of-arrays store of spherical particles (DESIGN.md, Data).
#include <bdem/core/error.hpp>
#include <bdem/core/vector.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace bdem {

// How far the particles may have moved: no particle moved more than
// `moved` since epoch `epoch` began (Simulation::motion()).
template <class S = double>
struct MotionBound {
  S moved = S(0);
  std::uint64_t epoch = 0;
};

// Every column has size() rows, always.
template <class S = double>
class ParticleStore {
public:
  using Scalar = S;

  Vec3Column<S> position, velocity, spin, force, torque;
  std::vector<S> radius, mass, inertia;
  std::vector<PhaseId> phase;

  std::size_t size() const { return radius.size(); }
  bool empty() const { return radius.empty(); }

  void reserve(std::size_t n) {
    for (auto* c : {&position, &velocity, &spin, &force, &torque}) c->reserve(n);
    for (auto* c : {&radius, &mass, &inertia}) c->reserve(n);
    phase.reserve(n);
  }

  // Adds a solid sphere of the given density; returns its index.
  Index add(const Vec3<S>& x, S r, S density, PhaseId ph) {
    require_positive(density, "particle density");
    const S m = S(4) / S(3) * pi<S> * r * r * r * density;
    return add_with_mass(x, r, m, S(2) / S(5) * m * r * r, ph);
  }

  // Adds a sphere with explicit mass and moment of inertia.
  Index add_with_mass(const Vec3<S>& x, S r, S m, S I, PhaseId ph) {
    const auto n = size();
    for (int k = 0; k < 3; ++k)
      require(std::isfinite(x[k]), detail::concat("particle ", n, " position[", k, "]"), x[k],
              "must be finite");
    require(std::isfinite(r) && r > S(0), detail::concat("particle ", n, " radius"), r,
            "must be finite and > 0");
    require(std::isfinite(m) && m > S(0), detail::concat("particle ", n, " mass"), m,
            "must be finite and > 0");
    require(std::isfinite(I) && I > S(0), detail::concat("particle ", n, " inertia"), I,
            "must be finite and > 0");
    position.push_back(x);
    velocity.push_back(Vec3<S>::Zero());
    spin.push_back(Vec3<S>::Zero());
    force.push_back(Vec3<S>::Zero());
    torque.push_back(Vec3<S>::Zero());
    radius.push_back(r);
    mass.push_back(m);
    inertia.push_back(I);
    phase.push_back(ph);
    return static_cast<Index>(n);
  }

  void clear_forces() {
    for (auto& f : force) f.setZero();
    for (auto& t : torque) t.setZero();
  }

  // Checkpoints (io/checkpoint.hpp): every column, in a fixed order.
  template <class Archive>
  void checkpoint(Archive& ar) {
    ar(position); ar(velocity); ar(spin); ar(force); ar(torque);
    ar(radius); ar(mass); ar(inertia); ar(phase);
  }

  // Reorders every column by `order` (new index k holds old particle order[k]).
  void permute(const std::vector<Index>& order) {
    auto apply = [&](auto& column) {
      auto copy = column;
      for (std::size_t k = 0; k < order.size(); ++k) column[k] = copy[order[k]];
    };
    apply(position); apply(velocity); apply(spin); apply(force); apply(torque);
    apply(radius); apply(mass); apply(inertia); apply(phase);
  }
};

}  // namespace bdem
