#pragma once
// Statistics of a packing (shared by make_packing and the tests): counts
// and volume fractions per phase, solid fraction, the aggregate grading
// achieved against its target at every sieve, the largest overlap and the
// largest protrusion out of the domain, and, once bonded (Eq. 1), bonds
// per phase pair and the mean bond coordination per phase.
#include <bdem/core/bonds.hpp>
#include <bdem/core/error.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/packing/domain.hpp>
#include <bdem/packing/grading.hpp>
#include <bdem/packing/packing.hpp>
#include <bdem/search/cell_grid.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

namespace bdem {

template <class S = double>
struct PhaseStatistics {
  std::string name;
  std::size_t count = 0;
  S volume_fraction = S(0);  // phase volume / domain volume
  S r_min = S(0), r_max = S(0), r_mean = S(0);
  S bond_coordination = S(0);     // mean number of bonds per particle (after bonding)
  S contact_coordination = S(0);  // mean number of touching neighbours (gap < contact_gap)
};

template <class S = double>
struct SieveRow {
  S size = S(0);      // sieve opening, m
  S target = S(0);    // passing fraction of the grading curve
  S achieved = S(0);  // passing fraction of the aggregates
};

template <class S = double>
struct BondCount {
  std::string pair;  // phase-pair name, e.g. "mortar-mortar"
  std::size_t count = 0;
};

template <class S = double>
struct PackingStatistics {
  std::size_t particles = 0;
  S domain_volume = S(0);
  S solid_fraction = S(0);
  std::vector<PhaseStatistics<S>> phases;
  std::optional<PhaseId> aggregate;  // the graded phase, if any
  S aggregate_fraction = S(0);
  std::vector<SieveRow<S>> sieve;
  S max_grading_error = S(0);        // max |achieved - target| over the sieves
  S max_overlap = S(0);              // max (r_i + r_j - d) / min(r_i, r_j); <= 0: no overlap
  S max_protrusion = S(0);           // max (r - clearance) / r; <= 0: all inside
  S contact_gap = S(0);              // gap / smaller radius counted as contact
  std::vector<BondCount<S>> bonds;   // after add_bond_statistics
  std::size_t bond_total = 0;
  std::size_t unbonded = 0;          // particles with no bond (rattlers)
};

// Geometry statistics. `grading`: the target curve of the phase named
// `graded_phase` (default: the curve in the packing's header, if any).
template <class S>
PackingStatistics<S> packing_statistics(const Packing<S>& packing,
                                        const std::type_identity_t<GradingCurve<S>>* grading = nullptr,
                                        const std::string& graded_phase = "aggregate",
                                        std::type_identity_t<S> contact_gap = S(1e-2)) {
  const auto domain = make_domain(packing.domain);
  PackingStatistics<S> st;
  st.particles = packing.size();
  st.domain_volume = domain->volume();
  st.contact_gap = contact_gap;
  st.phases.resize(packing.phase_names.size());
  for (std::size_t k = 0; k < st.phases.size(); ++k) {
    st.phases[k].name = packing.phase_names[k];
    st.phases[k].r_min = std::numeric_limits<S>::max();
  }
  std::vector<S> graded_diameters;
  if (packing.has_phase(graded_phase)) st.aggregate = packing.phase_id(graded_phase);
  S solid = S(0);
  st.max_protrusion = -std::numeric_limits<S>::max();
  for (std::size_t p = 0; p < packing.size(); ++p) {
    auto& ph = st.phases.at(packing.phase[p]);
    const S r = packing.radius[p];
    ++ph.count;
    ph.volume_fraction += sphere_volume(r);
    ph.r_min = std::min(ph.r_min, r);
    ph.r_max = std::max(ph.r_max, r);
    ph.r_mean += r;
    solid += sphere_volume(r);
    if (st.aggregate && packing.phase[p] == *st.aggregate) graded_diameters.push_back(2 * r);
    st.max_protrusion =
        std::max(st.max_protrusion, (r - domain->clearance(packing.position[p])) / r);
  }
  if (packing.size() == 0) st.max_protrusion = S(0);
  for (auto& ph : st.phases) {
    ph.volume_fraction /= st.domain_volume;
    if (ph.count) ph.r_mean /= S(ph.count);
    else ph.r_min = S(0);
  }
  st.solid_fraction = solid / st.domain_volume;
  if (st.aggregate) st.aggregate_fraction = st.phases[*st.aggregate].volume_fraction;

  // Target grading: given, or the one recorded by the generator.
  std::optional<GradingCurve<S>> curve;
  if (grading) {
    curve = *grading;
  } else if (packing.setting("grading_sieve") && packing.setting("grading_passing")) {
    GradingCurve<S> c;
    for (double v : detail::split_numbers(*packing.setting("grading_sieve"), "grading_sieve"))
      c.sieve.push_back(S(v));
    for (double v : detail::split_numbers(*packing.setting("grading_passing"), "grading_passing"))
      c.passing.push_back(S(v));
    c.validate("grading curve in the packing header");
    curve = c;
  }
  if (curve && st.aggregate) {
    const auto achieved = passing_fractions(*curve, graded_diameters);
    for (std::size_t k = 0; k < curve->size(); ++k) {
      st.sieve.push_back({curve->sieve[k], curve->passing[k], achieved[k]});
      st.max_grading_error =
          std::max(st.max_grading_error, std::abs(achieved[k] - curve->passing[k]));
    }
  }

  // Overlaps and touching neighbours.
  if (packing.size() > 1) {
    CellGridSearch<S> grid;
    S rmin = *std::min_element(packing.radius.begin(), packing.radius.end());
    PairList pairs;
    grid.find_pairs(std::span<const Vec3<S>>(packing.position), std::span<const S>(packing.radius),
                    S(1), contact_gap * rmin, pairs);
    st.max_overlap = -std::numeric_limits<S>::max();
    std::vector<std::size_t> touching(packing.size(), 0);
    for (std::size_t i = 0; i < pairs.rows(); ++i)
      for (Index k = pairs.offsets[i]; k < pairs.offsets[i + 1]; ++k) {
        const Index j = pairs.neighbours[k];
        const S ri = packing.radius[i], rj = packing.radius[j];
        const S small = std::min(ri, rj);
        const S overlap = ri + rj - (packing.position[j] - packing.position[i]).norm();
        st.max_overlap = std::max(st.max_overlap, overlap / small);
        if (overlap > -contact_gap * small) {
          ++touching[i];
          ++touching[j];
        }
      }
    if (pairs.size() == 0) st.max_overlap = -contact_gap;  // no pair even within the gap
    for (std::size_t p = 0; p < packing.size(); ++p)
      st.phases[packing.phase[p]].contact_coordination += S(touching[p]);
    for (auto& ph : st.phases)
      if (ph.count) ph.contact_coordination /= S(ph.count);
  }
  return st;
}

// Solid fraction along the domain's z axis (the cylinder's axis, the
// prism's length_z): the domain cut into `slices` slabs of equal height
// (or slabs of about `slice_width` when slices is 0), each slab's share of
// every sphere's volume (exact: sphere segments between two planes) over
// the slab's volume, in total and per phase. The end slabs show the wall
// effect of the flat end faces (docs/PACKING.md).
template <class S = double>
struct AxialSlice {
  S z_low = S(0), z_high = S(0);
  S solid_fraction = S(0);
  std::vector<S> phase_fraction;  // per packing phase
};

// Volume of the part of a sphere (centre height c, radius r) between the
// planes z = a and z = b (a <= b).
template <class S>
S sphere_slab_volume(S c, S r, S a, S b) {
  const S lo = std::max(a, c - r) - c, hi = std::min(b, c + r) - c;
  if (!(hi > lo)) return S(0);
  auto primitive = [r](S t) { return r * r * t - t * t * t / S(3); };
  return pi<S> * (primitive(hi) - primitive(lo));
}

template <class S>
std::vector<AxialSlice<S>> axial_solid_fraction_profile(const Packing<S>& packing,
                                                        std::type_identity_t<S> slice_width,
                                                        std::size_t slices = 0) {
  const auto domain = make_domain(packing.domain);
  const S z0 = domain->lower()[2], z1 = domain->upper()[2], height = z1 - z0;
  if (slices == 0) {
    require_positive(slice_width, "profile slice width");
    slices = std::max<std::size_t>(1, std::size_t(std::llround(double(height / slice_width))));
  }
  const S width = height / S(slices);
  // Both domains are extruded along z: slab volume = domain volume / height x width.
  const S slab_volume = domain->volume() / height * width;
  std::vector<AxialSlice<S>> out(slices);
  for (std::size_t k = 0; k < slices; ++k) {
    out[k].z_low = z0 + S(k) * width;
    out[k].z_high = k + 1 == slices ? z1 : z0 + S(k + 1) * width;
    out[k].phase_fraction.assign(packing.phase_names.size(), S(0));
  }
  for (std::size_t p = 0; p < packing.size(); ++p) {
    const S c = packing.position[p][2], r = packing.radius[p];
    const auto first = std::size_t(std::clamp<S>(std::floor((c - r - z0) / width), S(0), S(slices - 1)));
    const auto last = std::size_t(std::clamp<S>(std::floor((c + r - z0) / width), S(0), S(slices - 1)));
    for (std::size_t k = first; k <= last; ++k)
      out[k].phase_fraction.at(packing.phase[p]) +=
          sphere_slab_volume(c, r, out[k].z_low, out[k].z_high) / slab_volume;
  }
  for (auto& slice : out)
    for (S f : slice.phase_fraction) slice.solid_fraction += f;
  return out;
}

// The interior solid fraction of a profile: the mean of the slabs farther
// than `end_zone` from either end face (all slabs when none is).
template <class S>
S interior_solid_fraction(const std::vector<AxialSlice<S>>& profile, std::type_identity_t<S> end_zone) {
  if (profile.empty()) return S(0);
  const S z0 = profile.front().z_low, z1 = profile.back().z_high;
  S solid = S(0), length = S(0), all = S(0);
  for (const auto& s : profile) {
    const S w = s.z_high - s.z_low;
    all += s.solid_fraction * w;
    if (s.z_low >= z0 + end_zone && s.z_high <= z1 - end_zone) {
      solid += s.solid_fraction * w;
      length += w;
    }
  }
  return length > S(0) ? solid / length : all / (z1 - z0);
}

// The profile as a table (mm; one row per slab).
template <class S>
void print_axial_profile(std::ostream& out, const std::vector<AxialSlice<S>>& profile,
                         const std::vector<std::string>& phase_names) {
  char line[256];
  out << "solid fraction along z (slabs):\n      z mm           solid";
  for (const auto& name : phase_names) {
    std::snprintf(line, sizeof line, " %10s", name.c_str());
    out << line;
  }
  out << "\n";
  for (const auto& s : profile) {
    std::snprintf(line, sizeof line, "  %6.2f-%6.2f   %6.4f", double(s.z_low) * 1e3,
                  double(s.z_high) * 1e3, double(s.solid_fraction));
    out << line;
    for (S f : s.phase_fraction) {
      std::snprintf(line, sizeof line, " %10.4f", double(f));
      out << line;
    }
    out << "\n";
  }
}

// Bonds per phase pair and mean bond coordination per phase. `table` is
// the table the bonds were made with (its pair indices are in the store);
// its phases are matched to the packing's by name.
template <class S, class State, class B, class C>
void add_bond_statistics(PackingStatistics<S>& st, const Packing<S>& packing,
                         const BondStore<S, State>& bonds, const PhaseTable<B, C>& table) {
  for (const auto& name : packing.phase_names) table.phase(name);  // unknown name: throws
  st.bonds.assign(table.pair_count(), {});
  for (std::size_t k = 0; k < table.pair_count(); ++k) st.bonds[k].pair = table.pair_name(PairIndex(k));
  std::vector<std::size_t> per_particle(packing.size(), 0);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    ++st.bonds.at(bonds.pair[b]).count;
    ++per_particle.at(bonds.i[b]);
    ++per_particle.at(bonds.j[b]);
  }
  st.bond_total = bonds.size();
  st.unbonded = std::size_t(std::count(per_particle.begin(), per_particle.end(), std::size_t(0)));
  for (auto& ph : st.phases) ph.bond_coordination = S(0);
  for (std::size_t p = 0; p < packing.size(); ++p)
    st.phases[packing.phase[p]].bond_coordination += S(per_particle[p]);
  for (auto& ph : st.phases)
    if (ph.count) ph.bond_coordination /= S(ph.count);
}

// Field name of a bonded phase pair: MM and ITZ for the concrete phases.
inline std::string bond_pair_label(const std::string& pair) {
  if (pair == "mortar-mortar") return "MM (mortar-mortar)";
  if (pair == "aggregate-mortar" || pair == "mortar-aggregate") return "ITZ (aggregate-mortar)";
  return pair;
}

// Human-readable report (mm for lengths).
template <class S>
void print_packing_statistics(std::ostream& out, const PackingStatistics<S>& st) {
  char line[256];
  std::snprintf(line, sizeof line, "particles: %zu   domain volume: %.6g mm^3\n", st.particles,
                double(st.domain_volume) * 1e9);
  out << line;
  for (const auto& ph : st.phases) {
    std::snprintf(line, sizeof line,
                  "  phase %-10s count %8zu  volume fraction %.4f  radius %.3f-%.3f mm (mean %.3f)\n",
                  ph.name.c_str(), ph.count, double(ph.volume_fraction), double(ph.r_min) * 1e3,
                  double(ph.r_max) * 1e3, double(ph.r_mean) * 1e3);
    out << line;
  }
  std::snprintf(line, sizeof line, "solid fraction: %.4f   aggregate volume fraction: %.4f\n",
                double(st.solid_fraction), double(st.aggregate_fraction));
  out << line;
  if (!st.sieve.empty()) {
    out << "aggregate grading (passing by volume):\n    sieve mm   target  achieved   error\n";
    for (const auto& row : st.sieve) {
      std::snprintf(line, sizeof line, "  %9.3f   %6.4f   %6.4f  %+7.4f\n", double(row.size) * 1e3,
                    double(row.target), double(row.achieved), double(row.achieved - row.target));
      out << line;
    }
    std::snprintf(line, sizeof line, "  max |error|: %.4f (%.2f percentage points)\n",
                  double(st.max_grading_error), 100 * double(st.max_grading_error));
    out << line;
  }
  std::snprintf(line, sizeof line,
                "max overlap / smaller radius: %.3g (<= 0: none)   max protrusion / radius: %.3g "
                "(<= 0: all inside)\n",
                double(st.max_overlap), double(st.max_protrusion));
  out << line;
  for (const auto& ph : st.phases) {
    std::snprintf(line, sizeof line,
                  "  coordination %-10s touching (gap < %.0e r): %.3f", ph.name.c_str(),
                  double(st.contact_gap), double(ph.contact_coordination));
    out << line;
    if (!st.bonds.empty()) {
      std::snprintf(line, sizeof line, "   bonds per particle: %.3f", double(ph.bond_coordination));
      out << line;
    }
    out << "\n";
  }
  if (!st.bonds.empty()) {
    std::snprintf(line, sizeof line, "bonds: %zu (particles without a bond: %zu)\n",
                  st.bond_total, st.unbonded);
    out << line;
    for (const auto& b : st.bonds) {
      if (b.count == 0) continue;
      std::snprintf(line, sizeof line, "  %-24s %9zu\n", bond_pair_label(b.pair).c_str(), b.count);
      out << line;
    }
  }
}

}  // namespace bdem
