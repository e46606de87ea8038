// Compile-only contract tests (DESIGN.md, Shape): conforming policy types
// pass each concept, non-conforming ones are rejected (checked with
// requires-expressions through the concepts themselves).
#include <bdem/bdem.hpp>

#include <cstdio>

using namespace bdem;

// Conforming policies of the library.
static_assert(BondLaw<LinearElasticBond<double>>);
static_assert(BondLaw<LinearElasticBond<float>>);
static_assert(ContactLaw<LinearContact<double>>);
static_assert(ContactLaw<HertzMindlinContact<double>>);
static_assert(Integrator<Leapfrog<double>>);
static_assert(NeighbourSearch<BruteForceSearch<double>>);

// A bond law whose kernel returns the wrong type.
struct WrongReturnBond : LinearElasticBond<double> {
  static double respond(const Params&, State&, BondStrain<double>&) { return 0; }
};
static_assert(!BondLaw<WrongReturnBond>);
// A bond law whose history is not trivially copyable (it would allocate per bond).
struct AllocatingStateBond : LinearElasticBond<double> {
  struct State { std::vector<double> history; };
  static BondStress<double> respond(const Params&, State&, BondStrain<double>&) { return {}; }
  static double damage(const State&) { return 0; }
  static double stored_energy_density(const Params&, const State&, const BondStrain<double>&) { return 0; }
};
static_assert(!BondLaw<AllocatingStateBond>);
// A bond law without parameter validation.
struct UncheckedBond {
  using Scalar = double;
  struct Params { double young = 1; };
  struct State {};
  static BondStress<double> respond(const Params&, State&, BondStrain<double>&) { return {}; }
  static double normal_modulus(const Params& p) { return p.young; }
  static double shear_modulus(const Params&) { return 0; }
  static double damage(const State&) { return 0; }
  static double stored_energy_density(const Params&, const State&, const BondStrain<double>&) { return 0; }
};
static_assert(!BondLaw<UncheckedBond>);
// A contact law that does not take the shear displacement.
struct NoShearContact {
  using Scalar = double;
  struct Params { void validate(std::string_view) const {} };
  static ContactForce<double> respond(const Params&, const ContactGeometry<double>&) { return {}; }
  static double normal_stiffness(const Params&, const ContactGeometry<double>&) { return 0; }
};
static_assert(!ContactLaw<NoShearContact>);
// An integrator without a scalar type.
struct NoScalarIntegrator {
  static StepReport<double> advance(ParticleStore<double>&, double, const IntegratorSettings<double>&) { return {}; }
};
static_assert(!Integrator<NoScalarIntegrator>);
// A search with the wrong signature (no margin).
struct NoMarginSearch {
  using Scalar = double;
  void find_pairs(std::span<const Vec3<double>>, std::span<const double>, double, PairList&) {}
};
static_assert(!NeighbourSearch<NoMarginSearch>);

// Models: a conforming bundle, one with a missing policy, one mixing scalars.
struct GoodModel {
  using Scalar = double;
  using BondLaw = LinearElasticBond<double>;
  using ContactLaw = LinearContact<double>;
  using NeighbourSearch = BruteForceSearch<double>;
  using Integrator = Leapfrog<double>;
};
static_assert(SimulationModel<GoodModel>);
struct NoSearchModel {
  using Scalar = double;
  using BondLaw = LinearElasticBond<double>;
  using ContactLaw = LinearContact<double>;
  using Integrator = Leapfrog<double>;
};
static_assert(!SimulationModel<NoSearchModel>);
struct MixedScalarModel : GoodModel {
  using BondLaw = LinearElasticBond<float>;
};
static_assert(!SimulationModel<MixedScalarModel>);

int main() {
  std::puts("concept_policies: all static checks passed at compile time");
  return 0;
}
