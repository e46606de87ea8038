#pragma once
// Sample domains of the packing generator (MODEL.md 5): the cylinder of
// the compression test and a rectangular prism, behind one interface so
// that more shapes can be added (derive from Domain, give it a kind name
// and parameters, add a branch to make_domain).
//
// Frames (also written in the packing file header):
//   cylinder diameter D height H: axis z, x^2 + y^2 <= (D/2)^2, 0 <= z <= H;
//   prism length_x a length_y b length_z c: [0, a] x [0, b] x [0, c].
#include <bdem/core/error.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/packing/random.hpp>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace bdem {

// A domain as data: a kind name and named parameters (what the packing
// file header stores).
template <class S = double>
struct DomainSpec {
  std::string kind;
  std::vector<std::pair<std::string, S>> parameters;

  S get(const std::string& name) const {
    for (const auto& [key, value] : parameters)
      if (key == name) return value;
    throw Error(detail::concat("domain ", kind, ": parameter '", name, "' is missing"));
  }
  friend bool operator==(const DomainSpec&, const DomainSpec&) = default;

  static DomainSpec cylinder(S diameter, S height) {
    return {"cylinder", {{"diameter", diameter}, {"height", height}}};
  }
  static DomainSpec prism(S lx, S ly, S lz) {
    return {"prism", {{"length_x", lx}, {"length_y", ly}, {"length_z", lz}}};
  }
};

// A flat wall a sphere presses on: inward unit normal and overlap depth.
template <class S>
struct WallContact {
  Vec3<S> normal = Vec3<S>::Zero();  // points into the domain
  S overlap = S(0);                   // > 0
};

template <class S = double>
class Domain {
public:
  static constexpr int max_wall_contacts = 6;

  virtual ~Domain() = default;
  virtual DomainSpec<S> spec() const = 0;
  virtual S volume() const = 0;
  virtual Vec3<S> lower() const = 0;  // bounding box
  virtual Vec3<S> upper() const = 0;
  // Distance from x to the boundary, > 0 inside (a sphere of radius r is
  // inside iff clearance(x) >= r).
  virtual S clearance(const Vec3<S>& x) const = 0;
  // Diameter of the largest sphere that fits.
  virtual S inscribed_diameter() const = 0;
  // The walls a sphere (x, r) overlaps; writes at most max_wall_contacts
  // entries and returns their number. Hot loop: never throws.
  virtual int wall_contacts(const Vec3<S>& x, S r, WallContact<S>* out) const = 0;

  std::string kind() const { return spec().kind; }

  // Uniform point whose clearance is at least `margin` (rejection in the
  // bounding box; every domain here is convex and fills its box well).
  Vec3<S> random_point(PackingRandom& rng, S margin) const {
    require(S(2) * margin < inscribed_diameter(), "domain sampling margin", margin,
            detail::concat("must be below half the inscribed diameter (", inscribed_diameter(),
                           ")"));
    const Vec3<S> lo = (lower().array() + margin).matrix();
    const Vec3<S> hi = (upper().array() - margin).matrix();
    for (;;) {
      Vec3<S> x;
      for (int k = 0; k < 3; ++k) x[k] = rng.uniform(lo[k], hi[k]);
      if (clearance(x) >= margin) return x;
    }
  }

  // Uniform point on the plane at `margin` from the lower (top = false) or
  // upper end face z = lower().z() / upper().z(), at least `margin` from the
  // side walls: the centre of a sphere of radius `margin` resting on that
  // face. Every domain here is a prism along z (the end faces are flat and
  // the cross-section is the same at every height).
  Vec3<S> random_point_on_end(PackingRandom& rng, S margin, bool top) const {
    require(S(2) * margin < inscribed_diameter(), "domain sampling margin", margin,
            detail::concat("must be below half the inscribed diameter (", inscribed_diameter(),
                           ")"));
    const Vec3<S> lo = (lower().array() + margin).matrix();
    const Vec3<S> hi = (upper().array() - margin).matrix();
    const S mid = (lower()[2] + upper()[2]) / 2;
    for (;;) {
      Vec3<S> x(rng.uniform(lo[0], hi[0]), rng.uniform(lo[1], hi[1]), mid);
      if (clearance(x) >= margin) {
        x[2] = top ? hi[2] : lo[2];
        return x;
      }
    }
  }
};

template <class S = double>
class CylinderDomain final : public Domain<S> {
public:
  CylinderDomain(S diameter, S height) : radius_(diameter / 2), height_(height) {
    require_positive(diameter, "cylinder diameter");
    require_positive(height, "cylinder height");
  }
  S radius() const { return radius_; }
  S height() const { return height_; }

  DomainSpec<S> spec() const override { return DomainSpec<S>::cylinder(2 * radius_, height_); }
  S volume() const override { return pi<S> * radius_ * radius_ * height_; }
  Vec3<S> lower() const override { return {-radius_, -radius_, S(0)}; }
  Vec3<S> upper() const override { return {radius_, radius_, height_}; }
  S clearance(const Vec3<S>& x) const override {
    const S rho = std::sqrt(x[0] * x[0] + x[1] * x[1]);
    return std::min({radius_ - rho, x[2], height_ - x[2]});
  }
  S inscribed_diameter() const override { return std::min(2 * radius_, height_); }
  int wall_contacts(const Vec3<S>& x, S r, WallContact<S>* out) const override {
    int n = 0;
    const S rho2 = x[0] * x[0] + x[1] * x[1];
    const S reach = radius_ - r;
    if (reach <= S(0) || rho2 > reach * reach) {
      const S rho = std::sqrt(rho2);
      if (rho > S(0)) {
        out[n].normal = Vec3<S>(-x[0] / rho, -x[1] / rho, S(0));
        out[n++].overlap = rho - reach;
      }
    }
    if (x[2] < r) out[n++] = {Vec3<S>(0, 0, 1), r - x[2]};
    if (x[2] > height_ - r) out[n++] = {Vec3<S>(0, 0, -1), x[2] - (height_ - r)};
    return n;
  }

private:
  S radius_, height_;
};

template <class S = double>
class PrismDomain final : public Domain<S> {
public:
  PrismDomain(S lx, S ly, S lz) : length_(lx, ly, lz) {
    require_positive(lx, "prism length_x");
    require_positive(ly, "prism length_y");
    require_positive(lz, "prism length_z");
  }
  const Vec3<S>& lengths() const { return length_; }

  DomainSpec<S> spec() const override {
    return DomainSpec<S>::prism(length_[0], length_[1], length_[2]);
  }
  S volume() const override { return length_[0] * length_[1] * length_[2]; }
  Vec3<S> lower() const override { return Vec3<S>::Zero(); }
  Vec3<S> upper() const override { return length_; }
  S clearance(const Vec3<S>& x) const override {
    S c = std::numeric_limits<S>::max();
    for (int k = 0; k < 3; ++k) c = std::min({c, x[k], length_[k] - x[k]});
    return c;
  }
  S inscribed_diameter() const override { return length_.minCoeff(); }
  int wall_contacts(const Vec3<S>& x, S r, WallContact<S>* out) const override {
    int n = 0;
    for (int k = 0; k < 3; ++k) {
      if (x[k] < r) {
        out[n].normal = Vec3<S>::Unit(k);
        out[n++].overlap = r - x[k];
      }
      if (x[k] > length_[k] - r) {
        out[n].normal = -Vec3<S>::Unit(k);
        out[n++].overlap = x[k] - (length_[k] - r);
      }
    }
    return n;
  }

private:
  Vec3<S> length_;
};

// The domain a spec describes; throws bdem::Error for an unknown kind or
// a missing or invalid parameter.
template <class S>
std::unique_ptr<Domain<S>> make_domain(const DomainSpec<S>& spec) {
  auto check_keys = [&](std::initializer_list<const char*> keys) {
    for (const auto& [key, value] : spec.parameters) {
      bool known = false;
      for (const char* k : keys) known = known || key == k;
      if (!known) throw Error(detail::concat("domain ", spec.kind, ": unknown parameter '", key, "'"));
    }
    for (const char* k : keys) spec.get(k);  // a missing one: throws, naming it
    require(spec.parameters.size() == keys.size(),
            detail::concat("domain ", spec.kind, " parameter count"), spec.parameters.size(),
            detail::concat("must be ", keys.size(), " (a parameter is given twice)"));
  };
  if (spec.kind == "cylinder") {
    check_keys({"diameter", "height"});
    return std::make_unique<CylinderDomain<S>>(spec.get("diameter"), spec.get("height"));
  }
  if (spec.kind == "prism") {
    check_keys({"length_x", "length_y", "length_z"});
    return std::make_unique<PrismDomain<S>>(spec.get("length_x"), spec.get("length_y"),
                                            spec.get("length_z"));
  }
  throw Error(detail::concat("domain kind = ", spec.kind, ": unknown (known: cylinder, prism)"));
}

}  // namespace bdem
