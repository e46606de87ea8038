// Compile-time contract: every shipped bond law satisfies bdem::BondLaw
// (laws/concepts.hpp); types that break the contract are rejected; the
// single-bond driver accepts any conforming law.
#include <bdem/laws/concepts.hpp>
#include <bdem/laws/cpm_bond.hpp>
#include <bdem/laws/cyclic_damage_bond.hpp>
#include <bdem/laws/parallel_bond.hpp>
#include <bdem/laws/single_bond_driver.hpp>

#include <cstdio>
#include <string_view>

static_assert(bdem::BondLaw<bdem::CyclicDamageBond<double>>);
static_assert(bdem::BondLaw<bdem::CyclicDamageBond<float>>);
static_assert(bdem::BondLaw<bdem::ParallelBond<double>>);
static_assert(bdem::BondLaw<bdem::ParallelBond<float>>);
static_assert(bdem::BondLaw<bdem::CpmBond<double>>);
static_assert(bdem::BondLaw<bdem::CpmBond<float>>);

namespace {
// Missing validate(): not a bond law.
struct NoValidate {
  using Scalar = double;
  struct Params {};
  struct State {};
  static bdem::BondStress<double> respond(const Params&, State&, bdem::BondStrain<double>&) {
    return {};
  }
  static double normal_modulus(const Params&) { return 1; }
  static double shear_modulus(const Params&) { return 1; }
  static double stored_energy_density(const Params&, const State&, const bdem::BondStrain<double>&) {
    return 0;
  }
  static double damage(const State&) { return 0; }
};
static_assert(!bdem::BondLaw<NoValidate>);

// respond returning a plain double: rejected.
struct WrongRespond {
  using Scalar = double;
  struct Params { void validate(std::string_view) const {} };
  struct State {};
  static double respond(const Params&, State&, bdem::BondStrain<double>&) { return 0; }
  static double normal_modulus(const Params&) { return 1; }
  static double shear_modulus(const Params&) { return 1; }
  static double stored_energy_density(const Params&, const State&, const bdem::BondStrain<double>&) {
    return 0;
  }
  static double damage(const State&) { return 0; }
};
static_assert(!bdem::BondLaw<WrongRespond>);

// Non-trivially-copyable state (would allocate per bond): rejected.
struct HeapState {
  using Scalar = double;
  struct Params { void validate(std::string_view) const {} };
  struct State { State() = default; State(const State&) {} State& operator=(const State&) { return *this; } };
  static bdem::BondStress<double> respond(const Params&, State&, bdem::BondStrain<double>&) {
    return {};
  }
  static double normal_modulus(const Params&) { return 1; }
  static double shear_modulus(const Params&) { return 1; }
  static double stored_energy_density(const Params&, const State&, const bdem::BondStrain<double>&) {
    return 0;
  }
  static double damage(const State&) { return 0; }
};
static_assert(!bdem::BondLaw<HeapState>);

// Integer scalar: rejected.
struct IntScalar {
  using Scalar = int;
  struct Params { void validate(std::string_view) const {} };
  struct State {};
};
static_assert(!bdem::BondLaw<IntScalar>);

template <class T>
concept Drivable = requires { typename bdem::SingleBondDriver<T>; };
static_assert(Drivable<bdem::CyclicDamageBond<double>>);
}  // namespace

int main() {
  // The driver instantiates for every law.
  bdem::SingleBondDriver<bdem::CyclicDamageBond<double>> a({});
  bdem::SingleBondDriver<bdem::ParallelBond<double>> b({});
  bdem::SingleBondDriver<bdem::CpmBond<double>> c({});
  a.step(1e-5);
  b.step(1e-5);
  c.step(1e-5);
  // The scalar type is a template parameter: the float kernels compile and run.
  bdem::SingleBondDriver<bdem::CyclicDamageBond<float>> af({});
  bdem::SingleBondDriver<bdem::ParallelBond<float>> bf({});
  bdem::SingleBondDriver<bdem::CpmBond<float>> cf({});
  af.ramp({3e-4f, bdem::Vec3<float>(1e-3f, 0, 0)}, 30);
  bf.ramp({1e-5f, bdem::Vec3<float>(1e-5f, 0, 0)}, 3);
  cf.ramp({3e-4f, bdem::Vec3<float>(1e-4f, 0, 0)}, 30);
  if (!(af.state().D_t > 0 && cf.state().omega > 0 && bf.stress().normal > 0)) {
    std::puts("FAIL float kernels");
    return 1;
  }
  std::puts("bond-law contracts hold");
  return 0;
}
