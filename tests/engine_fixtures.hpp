#pragma once
// Small models and tables shared by the engine tests.
#include <bdem/bdem.hpp>
#include <bdem/packing/generator.hpp>

#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace fixtures {

// The OpenMP team size of the next parallel regions (no-op without OpenMP).
inline void set_threads(int t) {
#ifdef _OPENMP
  omp_set_num_threads(t);
#else
  (void)t;
#endif
}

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

// Spheres of radius r on a simple cubic lattice (spacing 2 r): the points
// with hypot(x, y) <= cells r, in `layers` layers from z = r up (a small
// cylinder for rig tests).
inline bdem::ParticleStore<double> lattice_cylinder(double r, int cells, int layers,
                                                    double density = 2400) {
  bdem::ParticleStore<double> p;
  for (int a = -cells; a <= cells; ++a)
    for (int b = -cells; b <= cells; ++b)
      for (int c = 0; c < layers; ++c) {
        const bdem::Vec3<double> x(2 * r * a, 2 * r * b, 2 * r * c + r);
        if (std::hypot(x.x(), x.y()) <= cells * r) p.add(x, r, density, 0);
      }
  return p;
}

// A small two-phase concrete cylinder (Fuller-graded aggregates, mortar
// radii 1.0-1.4 mm, 30 % aggregate, seed 3): a few hundred particles for
// rig, calibration and restart tests.
inline bdem::Packing<double> small_concrete_packing(double diameter, double height, double d_min,
                                                    double d_max, double solid_fraction) {
  bdem::PackingSettings<double> ps;
  ps.domain = bdem::DomainSpec<double>::cylinder(diameter, height);
  ps.grading = bdem::GradingCurve<double>::fuller(d_min, d_max, 0.5, 2);
  ps.aggregate_fraction = 0.3;
  ps.mortar = {1.0e-3, 1.4e-3};
  ps.seed = 3;
  ps.solid_fraction = solid_fraction;
  // The samples the engine tests were written on: without the end layers
  // (generator.hpp), whose loose end layers test_end_caps needs.
  ps.densify.end_layer_coverage = 0;
  return bdem::generate_packing(ps);
}

// Exponential softening with scales that give a gradual post-peak branch
// on the small packing above, gamma 0.5.
inline bdem::ConcreteParameters softening_concrete() {
  bdem::ConcreteParameters p;
  for (auto* b : {&p.mortar, &p.itz}) {
    b->softening = bdem::SofteningShape::exponential;
    b->tension_softening = 2e-3;
    b->shear_softening = 2e-3;
    b->compression_softening = 1e-3;
  }
  p.bonding.gamma = 0.5;
  return p;
}

// Concrete parameters for the small packing: the softening above with
// bond friction 0.8 and residual friction 0.5.
inline bdem::ConcreteParameters small_sample_concrete() {
  auto p = softening_concrete();
  for (auto* b : {&p.mortar, &p.itz}) {
    b->mu_b = 0.8;
    b->mu_r = 0.5;
  }
  return p;
}

// Concrete whose bonds break and leave (crack faces off, the law's
// default) within a short protocol: the softening above, sigma_c 60 MPa.
inline bdem::ConcreteParameters removing_concrete() {
  auto p = softening_concrete();
  for (auto* b : {&p.mortar, &p.itz}) {
    b->sigma_c = 60e6;
    b->crack_faces = false;
  }
  return p;
}

}  // namespace fixtures
