#pragma once
// Small models and tables shared by the engine tests.
#include <bdem/bdem.hpp>

namespace fixtures {

struct ElasticModel {
  using Scalar = double;
  using BondLaw = bdem::LinearElasticBond<double>;
  using ContactLaw = bdem::LinearContact<double>;
  using NeighbourSearch = bdem::BruteForceSearch<double>;
  using Integrator = bdem::Leapfrog<double>;
};

using ElasticTable = bdem::PhaseTable<ElasticModel::BondLaw::Params, ElasticModel::ContactLaw::Params>;

// One bonded phase: E_b, alpha; contacts: linear, same modulus.
inline ElasticTable one_phase_table(double young = 1e9, double alpha = 0.3, double friction = 0.5) {
  ElasticTable table({"mortar"});
  table.set_bond(0, 0, {young, alpha});
  table.set_contact_all({young, 0.5, friction});
  return table;
}

}  // namespace fixtures
