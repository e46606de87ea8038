// Compile-time contract of a bond law's optional hooks (laws/concepts.hpp):
// a state with a direction, a hot/cold split, moments and a vector path.
// Each hook is accepted when whole and rejected when half there; then, at
// run time, the bond store turns a directional state round when a
// reordering swaps a bond's ends.
#include "check.hpp"

#include <bdem/parallel/bond_batch.hpp>
#include <bdem/core/bonds.hpp>
#include <bdem/laws/concepts.hpp>
#include <bdem/laws/cpm_bond.hpp>
#include <bdem/laws/cyclic_damage_bond.hpp>
#include <bdem/laws/cyclic_damage_bond_lanes.hpp>
#include <bdem/laws/linear_elastic_bond.hpp>
#include <bdem/laws/parallel_bond.hpp>

#include <string_view>
#include <vector>

using namespace bdem;

namespace {
// The kernel every law below shares; State is the part under test.
template <class St>
struct Law {
  using Scalar = double;
  struct Params {
    void validate(std::string_view) const {}
  };
  using State = St;
  static BondStress<double> respond(const Params&, State&, BondStrain<double>&) { return {}; }
  static double normal_modulus(const Params&) { return 1; }
  static double shear_modulus(const Params&) { return 1; }
  static double stored_energy_density(const Params&, const State&, const BondStrain<double>&) {
    return 0;
  }
  static double damage(const State&) { return 0; }
};

// --- the kernel -----------------------------------------------------------------
struct Empty {};
static_assert(BondLaw<Law<Empty>>, "a minimal law: an empty state, the kernel");
static_assert(!MomentBondLaw<Law<Empty>>);

struct NoDamage {  // a required member missing
  using Scalar = double;
  using Params = Law<Empty>::Params;
  using State = Empty;
  static BondStress<double> respond(const Params&, State&, BondStrain<double>&) { return {}; }
  static double normal_modulus(const Params&) { return 1; }
  static double shear_modulus(const Params&) { return 1; }
  static double stored_energy_density(const Params&, const State&, const BondStrain<double>&) {
    return 0;
  }
};
static_assert(!BondLaw<NoDamage>);

// --- hook 1: direction ----------------------------------------------------------
struct Undeclared {  // a vector from i to j, and nothing said about it
  double slip[3] = {0, 0, 0};
};
static_assert(!LawStateDirection<Undeclared> && !BondLaw<Law<Undeclared>>);

struct Scalars {
  static constexpr bool has_direction = false;
  double kappa = 0;
};
static_assert(BondLaw<Law<Scalars>> && !DirectionalState<Scalars>);

struct Directed {
  static constexpr bool has_direction = true;
  double slip[3] = {0, 0, 0};
  void reverse_direction() {
    for (double& s : slip) s = -s;
  }
};
static_assert(BondLaw<Law<Directed>> && DirectionalState<Directed>);

struct DirectedWithoutHook {  // says it has a direction, cannot turn it round
  static constexpr bool has_direction = true;
  double slip[3] = {0, 0, 0};
};
static_assert(!DirectionalState<DirectedWithoutHook> && !BondLaw<Law<DirectedWithoutHook>>);

struct HookNeverCalled {  // a hook the store would never call
  static constexpr bool has_direction = false;
  double slip[3] = {0, 0, 0};
  void reverse_direction() {}
};
static_assert(!BondLaw<Law<HookNeverCalled>>);

struct DirectionNotBool {
  static constexpr int has_direction = 1;
  double slip[3] = {0, 0, 0};
  void reverse_direction() {}
};
static_assert(!DeclaresDirection<DirectionNotBool> && !BondLaw<Law<DirectionNotBool>>);

// --- hook 2: hot and cold parts -------------------------------------------------
struct HotPart {
  double kappa = 0;
};
struct ColdPart {
  double slip = 0;
};
struct Split : HotPart, ColdPart {
  using Hot = HotPart;
  using Cold = ColdPart;
  static constexpr bool has_direction = false;
};
static_assert(SplitLawState<Split> && BondLaw<Law<Split>>);

struct SplitWithExtra : HotPart, ColdPart {  // a third member would not be stored
  using Hot = HotPart;
  using Cold = ColdPart;
  static constexpr bool has_direction = false;
  double extra = 0;
};
static_assert(!SplitLawState<SplitWithExtra> && !BondLaw<Law<SplitWithExtra>>);

struct HotOnly : HotPart {  // names one part: not a split, not a plain state either
  using Hot = HotPart;
  static constexpr bool has_direction = false;
};
static_assert(!BondLaw<Law<HotOnly>>);

// --- hook 3: moments ------------------------------------------------------------
struct WithMoments : Law<Scalars> {
  using Law<Scalars>::respond;
  static BondStressWithMoments<double> respond(const Params&, State&, BondStrain<double>&,
                                               const BondRotation<double>&) {
    return {};
  }
};
static_assert(MomentBondLaw<WithMoments>);

struct MomentsLost : Law<Scalars> {  // takes the rotation, returns no moments
  using Law<Scalars>::respond;
  static BondStress<double> respond(const Params&, State&, BondStrain<double>&,
                                    const BondRotation<double>&) {
    return {};
  }
};
static_assert(!MomentBondLaw<MomentsLost> && !BondLaw<MomentsLost>);

// --- hook 4: a vector path ------------------------------------------------------
static_assert(BondLawLanesFor<BondLawLanes<CyclicDamageBond<double>>, CyclicDamageBond<double>>);
static_assert(BondLawLanes<CyclicDamageBond<double>>::vector_path);
static_assert(BondLawLanesFor<BondLawLanes<ParallelBond<double>>, ParallelBond<double>>);
static_assert(!BondLawLanes<ParallelBond<double>>::vector_path);
static_assert(BondLawLanesFor<BondLawLanes<WithMoments>, WithMoments>);

struct LanesUnsaid {  // a kernel, but no word on whether it is one
  struct Table {};
  using Kernel = unsigned (*)(const Table&);
  static Table table(const std::vector<Law<Scalars>::Params>&) { return {}; }
  static Kernel kernel(unsigned, const Table&) { return nullptr; }
};
static_assert(!BondLawLanesFor<LanesUnsaid, Law<Scalars>>);

struct LanesForMoments {  // the lanes write no moments
  static constexpr bool vector_path = true;
  struct Table {};
  using Kernel = unsigned (*)(const Table&);
  static Table table(const std::vector<WithMoments::Params>&) { return {}; }
  static Kernel kernel(unsigned, const Table&) { return nullptr; }
};
static_assert(!BondLawLanesFor<LanesForMoments, WithMoments>);
static_assert(BondLawLanesFor<LanesForMoments, Law<Scalars>>);

// --- the shipped laws -----------------------------------------------------------
static_assert(DirectionalState<CyclicDamageBond<double>::State>);
static_assert(SplitLawState<CyclicDamageBond<double>::State>);
static_assert(!DirectionalState<ParallelBond<double>::State>);
static_assert(!DirectionalState<CpmBond<double>::State>);
static_assert(!DirectionalState<LinearElasticBond<double>::State>);
}  // namespace

int main() {
  // Particles 0 and 1 trade places: the bond's ends swap, and its state
  // turns round with its shear displacement; a bond whose ends keep their
  // order is left as it was.
  BondStore<double, Directed> store;
  store.add(0, 1, 0, 1.0, 1.0, 0.5);
  store.add(1, 2, 0, 1.0, 1.0, 0.5);
  for (std::size_t b = 0; b < 2; ++b) {
    store.state[b].slip[0] = 1.0 + double(b);
    store.shear_displacement[b] = Vec3<double>(0, 2, 0);
  }
  store.renumber({1, 0, 2});  // new 0 = old 1, new 1 = old 0
  CHECK(store.i[0] == 0 && store.j[0] == 1);
  CHECK(store.state[0].slip[0] == -1.0);
  CHECK(store.shear_displacement[0][1] == -2.0);
  CHECK(store.i[1] == 0 && store.j[1] == 2);
  CHECK(store.state[1].slip[0] == 2.0);
  CHECK(store.shear_displacement[1][1] == 2.0);
  return check::report("concept_law_hooks");
}
