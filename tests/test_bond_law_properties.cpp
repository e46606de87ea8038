// Property test: 10^4 random strain paths per bond law, random parameters
// per path. Along every path and at every step: the dissipated energy
// (work in minus recoverable energy, SingleBondDriver) is never negative,
// stresses are finite, damage lies in [0, 1] and never decreases; a bond
// kept as a crack face after breakage is driven on to the path's end.
// Paths mix long ramps and single large jumps (one respond per jump), and
// cross between tension and compression many times.
#include <bdem/laws/cpm_bond.hpp>
#include <bdem/laws/cyclic_damage_bond.hpp>
#include <bdem/laws/parallel_bond.hpp>
#include <bdem/laws/single_bond_driver.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

using V = bdem::Vec3<double>;

namespace {
int failures = 0;
long checks = 0;

struct Range {
  double eps_lo, eps_hi, gamma;  // normal strain range, shear component range
};

// Fine paths: steps of at most `max_step` in strain (engine-like: a DEM
// step moves a bond by far less than its elastic range), where the
// trapezoid work is accurate and dissipation >= 0 is checked to a relative
// 1e-9 of the work turned over. Coarse paths: a few large jumps (one
// respond each), checked for finite stresses, damage bounds and monotone
// history only, since a trapezoid over a jump is not the work done.
template <class Law, class MakeParams, class Monotone>
void run(const char* name, MakeParams make, Range range, double max_step, Monotone monotone,
         int paths, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0;  // most negative dissipation / work scale
  long steps = 0, broken = 0, faces = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int path = 0; path < paths; ++path) {
    const bool coarse = path % 10 == 9;
    const auto params = make(rng);
    bdem::SingleBondDriver<Law> d(params);
    typename Law::State prev{};
    double scale = 0;  // sum of |work increments|
    double last_work = 0;
    const int segments = 3 + int(u(rng) * 8);
    bool bad = false;
    // (a bond kept as a crack face goes on along the path)
    auto gone = [&] { return d.broken() && !d.crack_face(); };
    for (int s = 0; s < segments && !gone() && !bad; ++s) {
      bdem::StrainPoint<double> target;
      // Segments stay near the origin often enough to cross between
      // tension and compression repeatedly.
      const double reach = u(rng) < 0.5 ? 1.0 : 0.3;
      target.normal = reach * (range.eps_lo + (range.eps_hi - range.eps_lo) * u(rng));
      for (int k = 0; k < 3; ++k)
        target.shear[k] = reach * range.gamma * (2 * u(rng) - 1) * (k == 2 ? 0.3 : 1);
      const double dist = std::max(std::abs(target.normal - d.strain().normal),
                                   (target.shear - d.strain().shear).cwiseAbs().maxCoeff());
      const double h = max_step * (0.2 + 0.8 * u(rng));
      const int n = coarse ? 1 + int(u(rng) * 3) : std::max(1, int(std::ceil(dist / h)));
      for (const auto& r : d.ramp(target, std::size_t(n))) {
        ++steps;
        scale += std::abs(r.work - last_work);
        last_work = r.work;
        const double tol = 1e-9 * scale + 1e-12;
        checks += 4;
        const bool finite = std::isfinite(r.stress.normal) && r.stress.shear.allFinite() &&
                            std::isfinite(r.work) && std::isfinite(r.stored);
        const bool dmg = r.damage >= 0 && r.damage <= 1 && r.stress.damage >= 0 && r.stress.damage <= 1;
        const bool diss = coarse || (r.dissipated >= -tol && r.stored >= 0);
        const bool mono = gone() || monotone(prev, r.state);
        if (!coarse && scale > 0) worst = std::min(worst, r.dissipated / scale);
        if (!(finite && dmg && diss && mono)) {
          if (++failures < 20)
            std::printf("FAIL %s path %d: finite %d damage %d (%.17g) dissipation %d (%.17g, work %.17g) "
                        "monotone %d\n",
                        name, path, finite, dmg, r.damage, diss, r.dissipated, r.work, mono);
          bad = true;
          break;
        }
        prev = r.state;
        if (gone()) { ++broken; break; }
      }
    }
    if (d.crack_face()) ++faces;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%-18s %d paths (%d coarse), %ld steps, %ld broke (removed), %ld went on as crack "
              "faces, min dissipation/sum|dW| = %.3g, %.2f s\n",
              name, paths, paths / 10, steps, broken, faces, worst, secs);
}

template <class R>
double pick(R& rng, double lo, double hi) {
  return lo + (hi - lo) * std::uniform_real_distribution<double>(0, 1)(rng);
}
}  // namespace

int main() {
  const int paths = 10000;
  using C = bdem::CyclicDamageBond<double>;
  run<C>(
      "CyclicDamageBond",
      [](auto& rng) {
        C::Params p;
        p.E_b = pick(rng, 10e9, 50e9);
        p.alpha = pick(rng, 0.1, 1.0);
        p.sigma_t = p.E_b * pick(rng, 0.5e-4, 2e-4);
        p.tension_softening = pick(rng, 2e-5, 5e-4);
        p.sigma_c = p.E_b * pick(rng, 0.5e-3, 2e-3);
        p.compression_softening = pick(rng, 1e-4, 3e-3);
        p.rho_c = pick(rng, 0, 1);
        p.cohesion = p.sigma_t * pick(rng, 0.5, 3);
        p.mu_b = pick(rng, 0, 1);
        p.mu_r = p.mu_b * pick(rng, 0, 1);
        p.shear_softening = pick(rng, 2e-5, 1e-3);
        p.w_c = pick(rng, 0, 1) < 0.3 ? 1.0 : pick(rng, 0, 1);
        // The paper's reading (damage only) on some paths, the revised
        // paths of MODEL.md 2.3 on the others, with and without crack faces.
        if (pick(rng, 0, 1) < 0.7) {
          p.compression_elastic_limit = pick(rng, 0.3, 1);
          p.compression_plastic_fraction = pick(rng, 0, 1);
          p.tension_residual_opening = pick(rng, 0, 0.9);
          p.residual_compaction = pick(rng, 0, 1) < 0.3 ? 0.0 : pick(rng, 2e-4, 5e-3);
          p.crack_faces = pick(rng, 0, 1) < 0.6;
        }
        p.softening = pick(rng, 0, 1) < 0.5 ? bdem::SofteningShape::linear
                                            : bdem::SofteningShape::exponential;
        p.break_tolerance = pick(rng, 0, 1) < 0.2 ? 0.0 : std::pow(10.0, pick(rng, -6, -2));
        return p;
      },
      Range{-4e-3, 1.2e-3, 2.5e-3}, 5e-6,
      [](const C::State& a, const C::State& b) {
        return b.D_t >= a.D_t && b.D_c >= a.D_c && b.D_s >= a.D_s && b.D_t <= 1 && b.D_c <= 1 &&
               b.D_s <= 1 && b.kappa_t >= a.kappa_t && b.kappa_c >= a.kappa_c &&
               b.kappa_s >= a.kappa_s && b.slip >= a.slip && b.ep_t >= a.ep_t &&
               b.ep_c >= a.ep_c && b.faces >= a.faces;
      },
      paths, 20180173);

  using B = bdem::ParallelBond<double>;
  run<B>(
      "ParallelBond",
      [](auto& rng) {
        B::Params p;
        p.young = pick(rng, 10e9, 50e9);
        p.kratio = pick(rng, 1, 4);
        p.tensile_strength = p.young * pick(rng, 0.5e-4, 2e-4);
        p.cohesion = p.tensile_strength * pick(rng, 0.5, 3);
        p.friction_coefficient = pick(rng, 0, 1);
        return p;
      },
      Range{-1.5e-3, 2.5e-4, 8e-4}, 5e-6, [](const B::State&, const B::State&) { return true; }, paths,
      20180174);

  using P = bdem::CpmBond<double>;
  run<P>(
      "CpmBond",
      [](auto& rng) {
        P::Params p;
        p.young = pick(rng, 10e9, 50e9);
        p.poisson = pick(rng, 0.1, 0.6);
        p.sigmaT = p.young * pick(rng, 0.5e-4, 3e-4);
        p.tanFrictionAngle = pick(rng, 0, 1.2);
        p.epsCrackOnset = pick(rng, 0.5e-4, 2e-4);
        p.damLaw = pick(rng, 0, 1) < 0.5 ? 0 : 1;
        p.relDuctility = pick(rng, 2, 40);
        p.omegaThreshold = pick(rng, 0, 1) < 0.5 ? 1.0 : pick(rng, 0.5, 0.999);
        if (pick(rng, 0, 1) < 0.4) {
          p.epsSoft = -pick(rng, 2e-4, 2e-3);
          p.relKnSoft = pick(rng, 0.05, 1);
        }
        p.equivStrainShearContrib = pick(rng, 0, 1) < 0.3 ? pick(rng, 0, 1) : 0.0;
        return p;
      },
      Range{-3e-3, 3e-3, 1.5e-3}, 5e-6,
      [](const P::State& a, const P::State& b) {
        return b.omega >= a.omega && b.omega <= 1 && b.kappaD >= a.kappaD && b.epsNPl <= a.epsNPl;
      },
      paths, 20180175);

  std::printf("%ld checks, %d failures\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
