#pragma once
// Monotonic calibration targets (MODEL.md 6-7) and the response measured on
// a monotonic compression curve, both in SI units, compression positive.
//
// Target curve: Popovics (1973), with the post-peak factor of Thorenfeldt,
// Tomaszewicz & Jensen (1987) as used by Collins & Mitchell (1991),
// "Prestressed Concrete Structures", eq. 3-3:
//     sigma / f_c = (eps/eps_c) n / (n - 1 + (eps/eps_c)^(n k)),
//     n = E / (E - f_c/eps_c),  k = 1 before the peak,
//     k = 0.67 + f_c[MPa] / 62 after it (k >= 1).
#include <bdem/core/error.hpp>
#include <bdem/rig/curve.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace bdem {

struct MonotonicTargets {
  double E = 30e9, nu = 0.2, f_c = 40e6, eps_c = 0.0022;  // reference concrete, MODEL.md 7
  bool thorenfeldt = true;                                 // post-peak factor k

  void validate() const {
    require_positive(E, "target E");
    require(std::isfinite(nu) && nu >= 0 && nu < 0.5, "target nu", nu, "must lie in [0, 0.5)");
    require_positive(f_c, "target f_c");
    require_positive(eps_c, "target eps_c");
    require(f_c / eps_c < E, "target f_c / eps_c", f_c / eps_c,
            detail::concat("the secant modulus at the peak must be below E = ", E));
  }
  double n() const { return E / (E - f_c / eps_c); }
  double stress(double eps) const {
    if (eps <= 0) return 0;
    const double x = eps / eps_c;
    const double k = (thorenfeldt && x > 1) ? std::max(1.0, 0.67 + f_c / 1e6 / 62.0) : 1.0;
    return f_c * x * n() / (n() - 1 + std::pow(x, n() * k));
  }
};

// Direct tension targets of fib Model Code 2010 for the compressive
// strength f_c [Pa]: f_ctm = 0.3 (f_c - 8 MPa)^(2/3) [MPa], G_F = 73
// f_c^0.18 [N/m] (f_c in MPa).
struct TensionTargets {
  double f_t = 0, G_F = 0;
};
inline TensionTargets fib2010_tension_targets(double f_c) {
  const double fcm = f_c / 1e6;
  return {0.3e6 * std::pow(std::max(fcm - 8, 0.0), 2.0 / 3.0), 73 * std::pow(fcm, 0.18)};
}

// What a monotonic curve shows: E and nu fitted between 10 % and 40 % of
// the peak on the first loading, f_c and eps_c at the peak, the stresses at
// 1.5, 2, 2.5 and 3 eps_c on the descending branch (NAN if not reached).
struct MonotonicResponse {
  double E = NAN, nu = NAN, f_c = NAN, eps_c = NAN;
  double stress_1_5 = NAN, stress_2 = NAN, stress_2_5 = NAN, stress_3 = NAN;
};

// Stress at `strain` on the first passage (linear interpolation), NAN if never reached.
inline double stress_at_strain(const std::vector<CurveRow>& rows, double strain) {
  for (std::size_t r = 1; r < rows.size(); ++r)
    if (rows[r - 1].strain < strain && rows[r].strain >= strain) {
      const double t = (strain - rows[r - 1].strain) / (rows[r].strain - rows[r - 1].strain);
      return rows[r - 1].stress + t * (rows[r].stress - rows[r - 1].stress);
    }
  return NAN;
}

inline MonotonicResponse monotonic_response(const std::vector<CurveRow>& rows) {
  MonotonicResponse m;
  double peak = -1;
  std::size_t at_peak = 0;
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (rows[k].stress > peak) {
      peak = rows[k].stress;
      at_peak = k;
      m.f_c = rows[k].stress;
      m.eps_c = rows[k].strain;
    }
  // Least squares over the first loading, before the peak, 10-40 % of f_c.
  double sx = 0, sy = 0, sxx = 0, sxy = 0, sl = 0, sxl = 0;
  int n = 0;
  for (std::size_t k = 0; k < at_peak && rows[k].segment == 0; ++k) {
    const auto& r = rows[k];
    if (r.stress < 0.1 * peak || r.stress > 0.4 * peak) continue;
    sx += r.strain; sy += r.stress; sxx += r.strain * r.strain; sxy += r.strain * r.stress;
    sl += r.lateral_strain; sxl += r.strain * r.lateral_strain;
    ++n;
  }
  if (n >= 3) {
    const double d = n * sxx - sx * sx;
    m.E = (n * sxy - sx * sy) / d;
    m.nu = (n * sxl - sx * sl) / d;  // slope of lateral (expansion) over axial strain
  }
  if (m.eps_c > 0) {
    m.stress_1_5 = stress_at_strain(rows, 1.5 * m.eps_c);
    m.stress_2 = stress_at_strain(rows, 2.0 * m.eps_c);
    m.stress_2_5 = stress_at_strain(rows, 2.5 * m.eps_c);
    m.stress_3 = stress_at_strain(rows, 3.0 * m.eps_c);
  }
  return m;
}

}  // namespace bdem
