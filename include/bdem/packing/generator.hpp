#pragma once
// The packing generator (MODEL.md 5).
//
//  1. Sizes. Aggregate diameters are drawn from the grading curve up to the
//     target aggregate volume fraction of the domain; mortar radii from
//     their own range up to the rest of the target solid fraction. These
//     are the final sizes: the packing has them exactly.
//  2. Placement without overlap. All radii are scaled by a common factor
//     s0 so that the solid fraction is `placement_fraction` (0.30 by
//     default), and the particles are placed largest first at uniform
//     random points inside the domain, a point being rejected if the sphere
//     overlaps one already placed (random sequential addition on a
//     multi-level cell grid). The mortar particles of the end layers
//     (end_layer_coverage) are placed right after the aggregates, resting
//     on the flat end faces: random points of the face, the centre at the
//     particle's radius from it.
//  3. Densification: radius growth with frictionless relaxation. The common
//     factor grows from s0 to 1 while the overlaps stay small; every
//     iteration moves each particle by its mass-weighted overlaps with its
//     neighbours and the walls (the displacement form of overdamped,
//     frictionless DEM with heavy-ball momentum), all particles from the
//     same old positions (Jacobi), so the result does not depend on the
//     iteration order or the thread count. Neighbours come from a Verlet
//     list with a skin, rebuilt on the multi-level grid: O(N) per iteration
//     for any size ratio. Growing all radii by one factor keeps the drawn
//     grading and fractions exact.
//  4. The radii are grown to (1 + final_overshoot) and relaxed until every
//     overlap is below final_overshoot / 2 of the smaller radius; setting
//     them back to their drawn values then leaves no overlap and every
//     sphere inside the domain.
//
// Bonding (Eq. 1) is a separate step on the finished packing
// (packing/bonding.hpp with bonding_topology() or a law's phase table).
#include <bdem/core/error.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/packing/domain.hpp>
#include <bdem/packing/grading.hpp>
#include <bdem/packing/packing.hpp>
#include <bdem/packing/random.hpp>
#include <bdem/packing/sphere_grid.hpp>
#include <bdem/search/cell_grid.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace bdem {

// Knobs of placement and densification (defaults tuned on the default and
// paper mixes; see docs/PACKING.md).
template <class S = double>
struct DensificationSettings {
  S placement_fraction = S(0.30);  // solid fraction at which particles are placed
  // Share of each flat end face (z = 0 and z = H) covered, at final size,
  // by the cross-sections (pi R^2) of the mortar particles placed resting
  // on it (step 2 of the file comment); 0: none (the generator before
  // them, whose end slabs were 0.69-0.76 as dense as the interior).
  S end_layer_coverage = S(0.7);
  S growth_rate = S(2e-3);         // relative radius growth per iteration
  S growth_overlap = S(0.1);      // grow only while max overlap / smaller radius < this
  S step = S(0.3);                 // fraction of the mass-weighted overlap moved per iteration
  S momentum = S(0.95);             // heavy-ball momentum in [0, 1)
  S skin = S(1.0);                 // Verlet skin / smallest (scaled) radius (speed only)
  S final_overshoot = S(1e-4);     // see step 4 of the file comment
  std::size_t max_iterations = 200000;
  // Jammed when the radii grow by less than 1e-4 (or, at full size, the
  // largest overlap does not halve) over this many iterations.
  std::size_t stall_iterations = 10000;
  std::size_t placement_attempts = 100000;  // per particle
  // Relaxation loops run in parallel (OpenMP) from this many particles on;
  // below, the barriers of a parallel loop on a busy machine cost more than
  // small loops gain. Does not change the result (not written to files).
  std::size_t parallel_min_particles = 20000;

  void validate() const {
    require(std::isfinite(placement_fraction) && placement_fraction > S(0) &&
                placement_fraction <= S(0.35),
            "densify placement_fraction", placement_fraction,
            "must lie in (0, 0.35] (random sequential placement jams near 0.38)");
    require(std::isfinite(end_layer_coverage) && end_layer_coverage >= S(0) &&
                end_layer_coverage <= S(0.8),
            "densify end_layer_coverage", end_layer_coverage,
            "must lie in [0, 0.8] (0: no end layers; past about 0.6 the end slabs gain "
            "nothing, docs/PACKING.md)");
    require(std::isfinite(growth_rate) && growth_rate > S(0) && growth_rate <= S(0.05),
            "densify growth_rate", growth_rate, "must lie in (0, 0.05]");
    require(std::isfinite(growth_overlap) && growth_overlap > S(0) && growth_overlap < S(0.5),
            "densify growth_overlap", growth_overlap, "must lie in (0, 0.5)");
    require(std::isfinite(step) && step > S(0) && step <= S(1), "densify step", step,
            "must lie in (0, 1]");
    require(std::isfinite(momentum) && momentum >= S(0) && momentum < S(1), "densify momentum",
            momentum, "must lie in [0, 1)");
    require(std::isfinite(skin) && skin > S(0) && skin <= S(2), "densify skin", skin,
            "must lie in (0, 2]");
    require(std::isfinite(final_overshoot) && final_overshoot > S(0) && final_overshoot <= S(0.01),
            "densify final_overshoot", final_overshoot, "must lie in (0, 0.01]");
    require(max_iterations > 0, "densify max_iterations", max_iterations, "must be > 0");
    require(stall_iterations >= 100, "densify stall_iterations", stall_iterations, "must be >= 100");
    require(placement_attempts > 0, "densify placement_attempts", placement_attempts, "must be > 0");
  }
};

template <class S = double>
struct PackingSettings {
  DomainSpec<S> domain = DomainSpec<S>::cylinder(S(0.04), S(0.08));
  GradingCurve<S> grading = GradingCurve<S>::fuller(S(5e-3), S(10e-3), S(0.5), 4);  // diameters
  S aggregate_fraction = S(0.375);             // aggregate volume / domain volume
  SizeRange<S> mortar{S(0.8e-3), S(1.6e-3)};   // mortar radii
  S solid_fraction = S(0.62);                  // all particles' volume / domain volume
  std::uint64_t seed = 1;
  DensificationSettings<S> densify;

  // Throws bdem::Error for an infeasible or malformed mix.
  void validate() const {
    const auto dom = make_domain(domain);
    grading.validate("aggregate grading curve");
    mortar.validate("mortar size range");
    densify.validate();
    require(std::isfinite(aggregate_fraction) && aggregate_fraction >= S(0) &&
                aggregate_fraction < S(1),
            "aggregate volume fraction", aggregate_fraction, "must lie in [0, 1)");
    require(std::isfinite(solid_fraction) && solid_fraction > S(0) && solid_fraction <= S(0.7405),
            "target solid fraction", solid_fraction,
            "must lie in (0, 0.7405] (0.7405: densest packing of equal spheres; random "
            "packings of concrete-like mixes reach about 0.62-0.68)");
    require(solid_fraction > aggregate_fraction, "target solid fraction", solid_fraction,
            detail::concat("must exceed the aggregate volume fraction (", aggregate_fraction,
                           "): mortar fills the rest (infeasible volume fractions)"));
    require(grading.max_size() <= dom->inscribed_diameter(), "largest aggregate diameter",
            grading.max_size(),
            detail::concat("is larger than the domain (largest sphere that fits: ",
                           dom->inscribed_diameter(), " m)"));
    require(2 * mortar.r_max <= dom->inscribed_diameter(), "largest mortar diameter",
            2 * mortar.r_max,
            detail::concat("is larger than the domain (largest sphere that fits: ",
                           dom->inscribed_diameter(), " m)"));
    // Counts must fit the index type (estimate from mean volumes).
    const S v = dom->volume();
    const S agg_mean = sphere_volume_from_diameter(grading.min_size());
    const double estimate = double(v * aggregate_fraction / agg_mean) +
                            double(v * (solid_fraction - aggregate_fraction) / mortar.mean_volume());
    require(estimate < 2.0e9, "estimated particle count", estimate, "must be below 2e9");
  }
};

// Presets. The default sample is the one the default cyclic example uses:
// a 40 mm x 80 mm cylinder (diameter >= 3 x the largest aggregate, as
// ASTM C31 asks of test cylinders), aggregates 5-10 mm diameter on the
// Fuller curve at volume fraction 0.375, mortar radii 0.8-1.6 mm (mean
// aggregate radius ~3x the mean mortar radius), total solid fraction 0.62:
// 3,296 particles with the default seed (the cost of its cyclic run:
// docs/PERFORMANCE.md).
template <class S = double>
PackingSettings<S> default_packing_settings() {
  return PackingSettings<S>{};
}

// The paper's sample (MODEL.md 1): 100 mm x 200 mm cylinder, aggregates
// 4.75-10 mm diameter, volume fraction 0.40, mortar radii 0.6-1.2 mm.
template <class S = double>
PackingSettings<S> paper_packing_settings() {
  PackingSettings<S> s;
  s.domain = DomainSpec<S>::cylinder(S(0.1), S(0.2));
  s.grading = GradingCurve<S>::fuller(S(4.75e-3), S(10e-3), S(0.5), 4);
  s.aggregate_fraction = S(0.40);
  s.mortar = {S(0.6e-3), S(1.2e-3)};
  s.solid_fraction = S(0.62);
  return s;
}

// What the generator did (not written to the file except the iterations).
template <class S = double>
struct PackingReport {
  std::size_t aggregates = 0, mortar = 0;
  S placement_scale = S(1);    // s0
  std::size_t placement_attempts = 0;
  std::size_t iterations = 0;  // relaxation iterations
  std::size_t list_builds = 0;
  S final_max_overlap = S(0);  // max overlap / smaller radius at the overshoot radii
  std::size_t end_layer = 0;   // mortar particles of each end layer
  std::size_t end_layer_in_volume = 0;  // of both, placed in the volume (no room on the face)
};

namespace detail {

// Morton (Z-order) key of a point on a 2^21 grid over a box.
template <class S>
std::uint64_t morton_key(const Vec3<S>& x, const Vec3<S>& lo, S inverse_cell) {
  std::uint64_t key = 0;
  for (int k = 0; k < 3; ++k) {
    const S q = std::floor((x[k] - lo[k]) * inverse_cell);
    std::uint64_t c = q <= S(0) ? 0 : q >= S(2097151) ? 2097151 : std::uint64_t(q);
    for (int b = 0; b < 21; ++b) key |= ((c >> b) & 1ull) << (3 * b + k);
  }
  return key;
}

}  // namespace detail

// Settings as header lines of the packing file, and back.
template <class S>
std::vector<std::pair<std::string, std::string>> packing_settings_to_header(
    const PackingSettings<S>& s) {
  std::vector<double> sieve(s.grading.sieve.begin(), s.grading.sieve.end());
  std::vector<double> passing(s.grading.passing.begin(), s.grading.passing.end());
  const auto& d = s.densify;
  return {
      {"generator", "bdem radius-growth frictionless-relaxation"},
      {"aggregate_volume_fraction", format_number(double(s.aggregate_fraction))},
      {"solid_fraction", format_number(double(s.solid_fraction))},
      {"grading_sieve", detail::join_numbers(sieve)},
      {"grading_passing", detail::join_numbers(passing)},
      {"mortar_radius_min", format_number(double(s.mortar.r_min))},
      {"mortar_radius_max", format_number(double(s.mortar.r_max))},
      {"placement_fraction", format_number(double(d.placement_fraction))},
      {"end_layer_coverage", format_number(double(d.end_layer_coverage))},
      {"growth_rate", format_number(double(d.growth_rate))},
      {"growth_overlap", format_number(double(d.growth_overlap))},
      {"relaxation_step", format_number(double(d.step))},
      {"relaxation_momentum", format_number(double(d.momentum))},
      {"verlet_skin", format_number(double(d.skin))},
      {"final_overshoot", format_number(double(d.final_overshoot))},
      {"max_iterations", std::to_string(d.max_iterations)},
      {"placement_attempts", std::to_string(d.placement_attempts)},
      {"stall_iterations", std::to_string(d.stall_iterations)},
  };
}

// The settings a generated packing records in its header (throws
// bdem::Error if one is missing or malformed).
template <class S>
PackingSettings<S> packing_settings_from_header(const Packing<S>& p) {
  auto text = [&](const char* key) -> const std::string& {
    const std::string* v = p.setting(key);
    if (!v) throw Error(detail::concat("packing setting ", key, ": missing from the header"));
    return *v;
  };
  auto number = [&](const char* key) {
    const auto v = detail::split_numbers(text(key), key);
    if (v.size() != 1)
      throw Error(detail::concat("packing setting ", key, ": expected one number, found ", v.size()));
    return S(v[0]);
  };
  auto count = [&](const char* key) {
    const S v = number(key);
    require(v >= S(0) && v == std::floor(v), detail::concat("packing setting ", key), v,
            "must be a non-negative integer");
    return std::size_t(v);
  };
  PackingSettings<S> s;
  s.domain = p.domain;
  s.seed = p.seed;
  s.aggregate_fraction = number("aggregate_volume_fraction");
  s.solid_fraction = number("solid_fraction");
  const auto sieve = detail::split_numbers(text("grading_sieve"), "grading_sieve");
  const auto passing = detail::split_numbers(text("grading_passing"), "grading_passing");
  s.grading.sieve.assign(sieve.begin(), sieve.end());
  s.grading.passing.assign(passing.begin(), passing.end());
  s.mortar = {number("mortar_radius_min"), number("mortar_radius_max")};
  auto& d = s.densify;
  d.placement_fraction = number("placement_fraction");
  // Packings written before the end layers have none.
  d.end_layer_coverage = p.setting("end_layer_coverage") ? number("end_layer_coverage") : S(0);
  d.growth_rate = number("growth_rate");
  d.growth_overlap = number("growth_overlap");
  d.step = number("relaxation_step");
  d.momentum = number("relaxation_momentum");
  d.skin = number("verlet_skin");
  d.final_overshoot = number("final_overshoot");
  d.max_iterations = count("max_iterations");
  d.placement_attempts = count("placement_attempts");
  d.stall_iterations = count("stall_iterations");
  s.validate();
  return s;
}

inline const std::vector<std::string>& packing_phase_names() {
  static const std::vector<std::string> names{"aggregate", "mortar"};
  return names;
}

// Generates the packing; throws bdem::Error for infeasible input and when
// placement or densification cannot reach the target (with the numbers).
template <class S>
Packing<S> generate_packing(const PackingSettings<S>& settings, PackingReport<S>* report = nullptr) {
  settings.validate();
  const auto domain = make_domain(settings.domain);
  const auto& ds = settings.densify;
  const S volume = domain->volume();

  // 1. Sizes.
  PackingRandom root(settings.seed);
  PackingRandom draw = root.split(1), place = root.split(2);
  std::vector<S> diameters =
      draw_aggregate_diameters(settings.grading, settings.aggregate_fraction * volume, draw);
  std::sort(diameters.begin(), diameters.end(), std::greater<S>());
  S aggregate_volume = S(0);
  for (S d : diameters) aggregate_volume += sphere_volume_from_diameter(d);
  std::vector<S> mortar = draw_radii(
      settings.mortar, std::max(S(0), settings.solid_fraction * volume - aggregate_volume), draw);
  std::sort(mortar.begin(), mortar.end(), std::greater<S>());

  const std::size_t n = diameters.size() + mortar.size();
  require(n > 0, "particle count", n, "must be > 0 (the domain is too small for the mix)");
  std::vector<S> radius(n);
  std::vector<PhaseId> phase(n);
  for (std::size_t k = 0; k < diameters.size(); ++k) {
    radius[k] = diameters[k] / 2;
    phase[k] = 0;
  }
  for (std::size_t k = 0; k < mortar.size(); ++k) {
    radius[diameters.size() + k] = mortar[k];
    phase[diameters.size() + k] = 1;
  }
  S solid = S(0);
  for (S r : radius) solid += sphere_volume(r);
  const S fraction = solid / volume;

  // 2. Placement at scaled radii, largest first.
  const S s0 = std::min(S(1), std::cbrt(ds.placement_fraction / fraction));
  std::vector<S> placed_radius(n);
  for (std::size_t i = 0; i < n; ++i) placed_radius[i] = s0 * radius[i];
  // End layers: mortar particles resting on the flat end faces. Uniform
  // placement puts no centre within a radius of a wall, and the
  // relaxation of an unjammed packing presses nothing onto it, which left
  // the end slabs of the default sample (2.5 mm) 0.69-0.76 as dense as the
  // interior: a weak layer under each platen. Per face, enough mortar
  // particles for their cross-sections (pi R^2) to cover end_layer_coverage
  // of it, taken at even steps through the (descending) mortar sizes, so
  // that they have the mortar's size distribution, alternately for the
  // lower and the upper face, are placed on the face (centre at the placed
  // radius from it) right after the aggregates; the relaxation then treats
  // them as any other. All other particles are placed in the volume as
  // before. Sizes and count are those drawn: the layers take mortar from
  // the interior, they add none.
  std::vector<std::int8_t> end_face(n, -1);  // -1: volume, 0: lower face, 1: upper face
  std::size_t end_layer = 0;                 // particles per face
  if (ds.end_layer_coverage > S(0) && !mortar.empty()) {
    const S face_area = volume / (domain->upper()[2] - domain->lower()[2]);
    S cross_sections = S(0);
    for (S r : mortar) cross_sections += pi<S> * r * r;
    const S mean_cross_section = cross_sections / S(mortar.size());
    end_layer = std::min(mortar.size() / 4,
                         std::size_t(std::llround(double(ds.end_layer_coverage * face_area /
                                                         mean_cross_section))));
    const std::size_t m = mortar.size(), chosen = 2 * end_layer;
    for (std::size_t j = 0; j < chosen; ++j)
      end_face[diameters.size() + (2 * j + 1) * m / (2 * chosen)] = std::int8_t(j % 2);
  }
  // Placement order: the aggregates, the end layers, the rest of the
  // mortar, each largest first (the end layers right after the aggregates,
  // while the faces are free of mortar).
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_partition(order.begin() + std::ptrdiff_t(diameters.size()), order.end(),
                        [&](std::size_t i) { return end_face[i] >= 0; });
  Vec3Column<S> x(n);
  std::size_t attempts_total = 0, end_layer_in_volume = 0;
  {
    InsertionGrid<S> grid(domain->lower(), domain->upper(), placed_radius);
    for (const std::size_t i : order) {
      bool ok = false;
      // An end layer particle that finds no room on its face (a face
      // crowded by aggregates) goes into the volume.
      for (int on_face = end_face[i] >= 0; !ok && on_face >= 0; --on_face) {
        for (std::size_t a = 0; a < ds.placement_attempts; ++a) {
          ++attempts_total;
          const Vec3<S> p = on_face ? domain->random_point_on_end(place, placed_radius[i], end_face[i] == 1)
                                    : domain->random_point(place, placed_radius[i]);
          if (!grid.overlaps(p, placed_radius[i])) {
            x[i] = p;
            grid.insert(Index(i), p);
            ok = true;
            break;
          }
        }
        if (!ok && on_face) ++end_layer_in_volume;
      }
      if (!ok)
        throw Error(detail::concat(
            "packing placement: no free position for particle ", i, " of ", n, " (radius ",
            placed_radius[i], " m) after ", ds.placement_attempts,
            " attempts at placement fraction ", ds.placement_fraction,
            "; lower densify.placement_fraction"));
    }
  }

  // Spatial (Morton) order: neighbours close in memory, here and in the
  // simulations that read the packing.
  {
    const Vec3<S> lo = domain->lower();
    const S rmin = *std::min_element(radius.begin(), radius.end());
    const S inverse_cell = S(1) / (2 * rmin * s0);
    std::vector<std::pair<std::uint64_t, Index>> keys(n);
    for (std::size_t i = 0; i < n; ++i) keys[i] = {detail::morton_key(x[i], lo, inverse_cell), Index(i)};
    std::sort(keys.begin(), keys.end());
    Vec3Column<S> x2(n);
    std::vector<S> r2(n);
    std::vector<PhaseId> p2(n);
    for (std::size_t k = 0; k < n; ++k) {
      x2[k] = x[keys[k].second];
      r2[k] = radius[keys[k].second];
      p2[k] = phase[keys[k].second];
    }
    x.swap(x2);
    radius.swap(r2);
    phase.swap(p2);
  }

  // 3.-4. Growth with frictionless relaxation.
  const S r_smallest = *std::min_element(radius.begin(), radius.end());
  // Position and final radius side by side: one neighbour, one load.
  struct Body {
    Vec3<S> x;
    S r;
  };
  std::vector<Body> body(n);
  for (std::size_t i = 0; i < n; ++i) body[i] = {x[i], radius[i]};
  Vec3Column<S> u(n, Vec3<S>::Zero()), delta(n, Vec3<S>::Zero()), x_build = x;
  std::vector<S> worst_of(n, S(0));
  std::vector<std::uint8_t> near_wall(n, 0);
  std::vector<Index> offsets, neighbours;
  CellGridSearch<S> grid;
  const S s_final = S(1) + ds.final_overshoot;
  const S final_tolerance = ds.final_overshoot / 2;
  const S headroom = S(0.02);
  S s = s0, s_build = S(0), skin = S(0);
  bool rebuild = true;
  std::size_t iteration = 0, builds = 0;
  S worst = S(0);
  const std::size_t stall_window = ds.stall_iterations;
  [[maybe_unused]] const bool parallel = n >= ds.parallel_min_particles;
  S s_window = s;
  S window_worst = std::numeric_limits<S>::max(), previous_window_worst = window_worst;
  bool stalled = false;
  for (;; ++iteration) {
    if (rebuild) {
      // Verlet list: pairs within s_build (1 + headroom) (R_i + R_j) + skin,
      // valid while no particle has moved skin / 2 and s grows by less than
      // the headroom; the same bound flags the particles that can reach a wall.
      s_build = s;
      skin = ds.skin * s * r_smallest;
      for (std::size_t i = 0; i < n; ++i) x[i] = body[i].x;
      grid.find_all_pairs(std::span<const Vec3<S>>(x), std::span<const S>(radius),
                          s_build * (1 + headroom), skin, offsets, neighbours);
      for (std::size_t i = 0; i < n; ++i)
        near_wall[i] = domain->clearance(x[i]) < s_build * (1 + headroom) * radius[i] + skin;
      x_build = x;
      rebuild = false;
      ++builds;
    }
    // Mass-weighted (m ~ R^3) overlap displacement of every particle, from
    // the same old positions.
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) if (parallel)
#endif
    for (std::ptrdiff_t ii = 0; ii < std::ptrdiff_t(n); ++ii) {
      const std::size_t i = std::size_t(ii);
      const Vec3<S> xi = body[i].x;
      const S Ri = body[i].r, ri = s * Ri, mi = Ri * Ri * Ri;
      Vec3<S> d = Vec3<S>::Zero();
      S w_i = S(0);
      for (Index k = offsets[i]; k < offsets[i + 1]; ++k) {
        const Index j = neighbours[k];
        const Body& bj = body[j];
        const Vec3<S> dx = xi - bj.x;
        const S reach = ri + s * bj.r;
        const S dist2 = dx.squaredNorm();
        if (dist2 >= reach * reach) continue;
        const S dist = std::sqrt(dist2);
        const S overlap = reach - dist;
        // Coincident centres (never in practice): push apart along a fixed axis.
        const Vec3<S> normal = dist > S(0) ? Vec3<S>(dx / dist)
                                           : Vec3<S>(i < j ? S(1) : S(-1), S(0), S(0));
        const S mj = bj.r * bj.r * bj.r;
        d += (mj / (mi + mj) * overlap) * normal;
        w_i = std::max(w_i, overlap / (s * std::min(Ri, bj.r)));
      }
      if (near_wall[i]) {
        WallContact<S> walls[Domain<S>::max_wall_contacts];
        const int nw = domain->wall_contacts(xi, ri, walls);
        for (int k = 0; k < nw; ++k) {
          d += walls[k].overlap * walls[k].normal;
          w_i = std::max(w_i, walls[k].overlap / ri);
        }
      }
      delta[i] = d;
      worst_of[i] = w_i;
    }
    worst = *std::max_element(worst_of.begin(), worst_of.end());
    if (s >= s_final && worst < final_tolerance) break;
    // Jammed: the radii have stopped growing (less than 1e-4 relative over
    // the last stall_window iterations) or the iteration budget is spent.
    // At full size: the largest overlap has not halved over the window.
    window_worst = std::min(window_worst, worst);
    if (iteration % stall_window == 0) {
      stalled = iteration > 0 && ((s < s_final && s < s_window * S(1.0001)) ||
                                  (s >= s_final && s_window >= s_final &&
                                   window_worst > S(0.5) * previous_window_worst));
      s_window = s;
      previous_window_worst = window_worst;
      window_worst = std::numeric_limits<S>::max();
    }
    if (iteration >= ds.max_iterations || stalled) {
      const S reached = fraction * (s / s_final) * (s / s_final) * (s / s_final);
      throw Error(detail::concat(
          "packing densification: the mix jams below the target solid fraction ",
          short_number(double(settings.solid_fraction)), ": after ", iteration, " iterations",
          stalled ? " (no progress over the last " : " (the limit densify.max_iterations",
          stalled ? std::to_string(stall_window) + " iterations)" : std::string(")"),
          s >= s_final ? " the radii reached their full size, but overlaps stay up to "
                       : " the radii reached only ",
          s >= s_final ? short_number(double(worst)) + " of the smaller radius"
                       : short_number(double(s / s_final)) + " of their size (solid fraction " +
                             short_number(double(reached)) + ", overlaps up to " +
                             short_number(double(worst)) + " of the smaller radius)",
          "; lower the solid fraction, widen the size ranges or raise densify.max_iterations"));
    }
    S moved2 = S(0);
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) reduction(max : moved2) if (parallel)
#endif
    for (std::ptrdiff_t ii = 0; ii < std::ptrdiff_t(n); ++ii) {
      const std::size_t i = std::size_t(ii);
      u[i] = ds.momentum * u[i] + ds.step * delta[i];
      body[i].x += u[i];
      moved2 = std::max(moved2, (body[i].x - x_build[i]).squaredNorm());
    }
    if (worst < ds.growth_overlap && s < s_final) s = std::min(s_final, s * (1 + ds.growth_rate));
    if (4 * moved2 > skin * skin || s > s_build * (1 + headroom)) rebuild = true;
  }

  for (std::size_t i = 0; i < n; ++i) x[i] = body[i].x;
  Packing<S> out;
  out.domain = settings.domain;
  out.phase_names = packing_phase_names();
  out.seed = settings.seed;
  out.settings = packing_settings_to_header(settings);
  out.settings.emplace_back("relaxation_iterations", std::to_string(iteration));
  out.position = std::move(x);
  out.radius = std::move(radius);
  out.phase = std::move(phase);
  if (report) {
    report->aggregates = diameters.size();
    report->mortar = mortar.size();
    report->placement_scale = s0;
    report->end_layer = end_layer;
    report->end_layer_in_volume = end_layer_in_volume;
    report->placement_attempts = attempts_total;
    report->iterations = iteration;
    report->list_builds = builds;
    report->final_max_overlap = worst;
  }
  return out;
}

}  // namespace bdem
