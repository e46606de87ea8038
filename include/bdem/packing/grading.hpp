#pragma once
// Size distributions of the packing (MODEL.md 5).
//
// Aggregates follow a grading curve given as data: a table of sieve sizes
// (sieve opening = sphere diameter, m, strictly increasing) and cumulative
// passing fractions by volume (non-decreasing, 0 at the smallest sieve and
// 1 at the largest). The curve describes the coarse aggregate only: what
// passes the smallest sieve belongs to the mortar. The default table is the
// Fuller/Talbot curve P(d) = (d/D)^n restricted to [d_min, D] and
// renormalised, P(d) = (d^n - d_min^n) / (D^n - d_min^n), n = 0.5 (Fuller).
//
// Drawing: the target aggregate volume is split over the sieve intervals
// by the table; each interval is filled, largest first, with diameters
// drawn so that the volume is spread uniformly in d inside the interval
// (the table is linear between sieves), i.e. number density ~ d^-3. A
// drawn particle is kept while it brings the interval's volume closer to
// its share; what is left over (less than half a particle) is carried to
// the next smaller interval, so every sieve is met to within half a
// particle of the adjacent interval and the total to within half of the
// smallest one.
//
// Mortar particles draw their radii uniformly from their own range.
#include <bdem/core/error.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/packing/random.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace bdem {

template <class S>
inline S sphere_volume_from_diameter(S d) {
  return pi<S> / S(6) * d * d * d;
}
template <class S>
inline S sphere_volume(S r) {
  return S(4) / S(3) * pi<S> * r * r * r;
}

template <class S = double>
struct GradingCurve {
  std::vector<S> sieve;    // sieve opening (sphere diameter), m, strictly increasing
  std::vector<S> passing;  // cumulative volume fraction passing, 0 ... 1, non-decreasing

  S min_size() const { return sieve.front(); }
  S max_size() const { return sieve.back(); }
  std::size_t size() const { return sieve.size(); }

  // Throws bdem::Error naming the row and the value that breaks the table.
  void validate(std::string_view context = "grading curve") const {
    using detail::concat;
    require(sieve.size() == passing.size(), concat(context, " passing count"), passing.size(),
            concat("must equal the sieve count (", sieve.size(), ")"));
    require(sieve.size() >= 2, concat(context, " sieve count"), sieve.size(),
            "must be >= 2 (a smallest and a largest sieve)");
    for (std::size_t k = 0; k < sieve.size(); ++k) {
      require(std::isfinite(sieve[k]) && sieve[k] > S(0), concat(context, " sieve[", k, "]"),
              sieve[k], "must be finite and > 0 (a size in m)");
      require(std::isfinite(passing[k]) && passing[k] >= S(0) && passing[k] <= S(1),
              concat(context, " passing[", k, "]"), passing[k], "must lie in [0, 1]");
      if (k > 0) {
        require(sieve[k] > sieve[k - 1], concat(context, " sieve[", k, "]"), sieve[k],
                concat("must be larger than sieve[", k - 1, "] = ", sieve[k - 1],
                       " (sizes strictly increasing)"));
        require(passing[k] >= passing[k - 1], concat(context, " passing[", k, "]"), passing[k],
                concat("must be >= passing[", k - 1, "] = ", passing[k - 1],
                       " (the grading table is not monotone)"));
      }
    }
    require(passing.front() == S(0), concat(context, " passing[0]"), passing.front(),
            "must be 0: the table describes the coarse aggregate only (renormalise a full "
            "curve: P' = (P - P(d_min)) / (1 - P(d_min)))");
    require(passing.back() == S(1), concat(context, " passing[last]"), passing.back(),
            "must be 1 (everything passes the largest sieve)");
  }

  // Passing fraction at size d (linear between sieves, 0 below, 1 above).
  S passing_at(S d) const {
    if (d <= sieve.front()) return d < sieve.front() ? S(0) : passing.front();
    if (d >= sieve.back()) return S(1);
    const auto it = std::upper_bound(sieve.begin(), sieve.end(), d);
    const std::size_t k = std::size_t(it - sieve.begin());  // sieve[k-1] <= d < sieve[k]
    const S t = (d - sieve[k - 1]) / (sieve[k] - sieve[k - 1]);
    return passing[k - 1] + t * (passing[k] - passing[k - 1]);
  }

  // Fuller/Talbot curve between d_min and d_max (diameters, m) with the
  // given exponent (0.5: Fuller), tabulated at `intervals` + 1 sieves in
  // geometric progression.
  static GradingCurve fuller(S d_min, S d_max, S exponent = S(0.5), int intervals = 4) {
    require_positive(d_min, "grading d_min");
    require_positive(d_max, "grading d_max");
    require(d_max > d_min, "grading d_max", d_max,
            detail::concat("must be larger than d_min = ", d_min, " (inverted size range)"));
    require_positive(exponent, "grading Fuller exponent");
    require(intervals >= 1 && intervals <= 1000, "grading sieve intervals", intervals,
            "must lie in [1, 1000]");
    GradingCurve c;
    const S lo = std::pow(d_min, exponent), hi = std::pow(d_max, exponent);
    for (int k = 0; k <= intervals; ++k) {
      S d = k == 0 ? d_min
            : k == intervals
                ? d_max
                : d_min * std::pow(d_max / d_min, S(k) / S(intervals));
      c.sieve.push_back(d);
      c.passing.push_back(k == 0 ? S(0)
                          : k == intervals ? S(1)
                                           : (std::pow(d, exponent) - lo) / (hi - lo));
    }
    c.validate("Fuller grading curve");
    return c;
  }
};

// Achieved passing fraction (by volume) of a set of diameters at each sieve.
template <class S>
std::vector<S> passing_fractions(const GradingCurve<S>& curve, const std::vector<S>& diameters) {
  std::vector<S> sorted = diameters;
  std::sort(sorted.begin(), sorted.end());
  S total = S(0);
  for (S d : sorted) total += sphere_volume_from_diameter(d);
  std::vector<S> out(curve.size(), S(0));
  std::size_t p = 0;
  S below = S(0);
  for (std::size_t k = 0; k < curve.size(); ++k) {
    while (p < sorted.size() && sorted[p] <= curve.sieve[k])
      below += sphere_volume_from_diameter(sorted[p++]);
    out[k] = total > S(0) ? below / total : S(0);
  }
  return out;
}

// Diameters of aggregates of total volume close to target_volume (see the
// file comment); returned largest interval first.
template <class S>
std::vector<S> draw_aggregate_diameters(const GradingCurve<S>& curve, S target_volume,
                                        PackingRandom& rng) {
  curve.validate();
  require_non_negative(target_volume, "target aggregate volume");
  std::vector<S> out;
  S carry = S(0);
  for (std::size_t k = curve.size() - 1; k-- > 0;) {
    const S a = curve.sieve[k], b = curve.sieve[k + 1];
    const S share = target_volume * (curve.passing[k + 1] - curve.passing[k]) + carry;
    S filled = S(0);
    if (share > S(0)) {
      // Inverse CDF of the density ~ d^-3 on [a, b].
      const S ia = S(1) / (a * a), ib = S(1) / (b * b);
      for (;;) {
        const S u = S(rng.uniform());
        const S d = std::min(b, std::max(a, S(1) / std::sqrt(ia - u * (ia - ib))));
        const S v = sphere_volume_from_diameter(d);
        if (filled + S(0.5) * v > share) break;
        out.push_back(d);
        filled += v;
      }
    }
    carry = share - filled;
  }
  return out;
}

// Radius range of a particle phase (uniform distribution of radii).
template <class S = double>
struct SizeRange {
  S r_min = S(0);
  S r_max = S(0);

  void validate(std::string_view context) const {
    using detail::concat;
    require(std::isfinite(r_min) && r_min > S(0), concat(context, " r_min"), r_min,
            "must be finite and > 0 (a radius in m)");
    require(std::isfinite(r_max) && r_max > S(0), concat(context, " r_max"), r_max,
            "must be finite and > 0 (a radius in m)");
    require(r_max >= r_min, concat(context, " r_max"), r_max,
            concat("must be >= r_min = ", r_min, " (inverted size range)"));
  }
  S mean_volume() const {  // E[4/3 pi r^3] for r uniform in [r_min, r_max]
    if (r_max == r_min) return sphere_volume(r_min);
    const S r4 = r_max * r_max * r_max * r_max - r_min * r_min * r_min * r_min;
    return S(4) / S(3) * pi<S> * r4 / (S(4) * (r_max - r_min));
  }
};

// Radii uniform in the range, of total volume close to target_volume (a
// particle is kept while it brings the total closer to the target).
template <class S>
std::vector<S> draw_radii(const SizeRange<S>& range, S target_volume, PackingRandom& rng,
                          std::string_view context = "mortar") {
  range.validate(context);
  require_non_negative(target_volume, detail::concat("target ", context, " volume"));
  std::vector<S> out;
  S filled = S(0);
  for (;;) {
    const S r = range.r_min + (range.r_max - range.r_min) * S(rng.uniform());
    const S v = sphere_volume(r);
    if (filled + S(0.5) * v > target_volume) break;
    out.push_back(r);
    filled += v;
  }
  return out;
}

}  // namespace bdem
