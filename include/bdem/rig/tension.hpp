#pragma once
// What a direct tension test shows (MODEL.md 6: tensile strength and
// fracture energy), computed from the curve rows alone (curve.csv), like
// the cycle quantities (cycles.hpp). The rig's sign convention holds in the
// rows (compression positive); here the tensile stress sigma_t = -stress
// and the tensile strain eps_t = -strain are positive in tension.
//   f_t    peak tensile stress [Pa] over the first pull segment (its rows and
//          the turning row after it), eps_t_peak the tensile strain there;
//   E_t    least-squares slope of sigma_t on eps_t over the rows before the
//          peak with 10-40 % of f_t (the rig's tensile Young's modulus);
//   G_F    fracture energy [J/m^2 = N/m]: the total work of the tensile force
//          over the platen displacement, from the start of the pull until the
//          tensile stress, past the peak, first falls below cutoff * f_t,
//          divided by the cross-section A0 (in a direct tension test of an
//          unnotched specimen the ligament is the whole section):
//              G_F = (1/A0) int F d(delta) = H0 int sigma_t d(eps_t)
//          (trapezoids over the rows, the crossing interpolated). This is the
//          work-of-fracture definition of RILEM TC 50-FMC (1985) and fib
//          Model Code 2010 (5.1.5.2): total work under the load-displacement
//          curve / ligament area. It equals the area under the stress-crack
//          opening curve int sigma dw, w = delta - sigma H0 / E, when the
//          bulk unloads elastically and the stress ends near zero (the
//          elastic part integrates to sigma_end^2 H0 / (2 E)).
//   G_F_post_peak  the same integral from the peak on only (the work of the
//          softening branch; G_F - G_F_post_peak is the work up to the peak).
//   softened       the stress fell below cutoff * f_t: otherwise G_F is the
//          work up to the last row, a lower bound.
#include <bdem/rig/curve.hpp>
#include <bdem/rig/protocol.hpp>

#include <cmath>
#include <vector>

namespace bdem {

struct TensionResponse {
  std::size_t segment = 0;       // the pull segment analysed
  double f_t = NAN, eps_t_peak = NAN, E_t = NAN;
  double G_F = NAN, G_F_post_peak = NAN;
  double eps_t_end = NAN;        // tensile strain where the integration stopped
  double cutoff = 0.01;          // fraction of f_t that ends the integration
  bool softened = false;
};

// The rows of segment `segment` and the first row after it, in time order.
inline std::vector<CurveRow> segment_rows(const std::vector<CurveRow>& rows, std::size_t segment) {
  std::vector<CurveRow> out;
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (rows[r].segment == segment) {
      out.push_back(rows[r]);
    } else if (!out.empty()) {
      out.push_back(rows[r]);
      break;
    }
  return out;
}

// The first pull segment of `protocol` in `rows` (height0: the rig's H0 [m]).
inline TensionResponse tension_response(const std::vector<CurveRow>& rows, const Protocol& protocol,
                                        double height0, double cutoff = 0.01) {
  require_positive(height0, "tension_response height0");
  require(std::isfinite(cutoff) && cutoff > 0 && cutoff < 1, "tension_response cutoff", cutoff,
          "must lie in (0, 1)");
  TensionResponse t;
  t.cutoff = cutoff;
  std::size_t s = 0;
  while (s < protocol.segments.size() && protocol.segments[s].kind != SegmentKind::pull_to_strain) ++s;
  t.segment = s;
  if (s == protocol.segments.size()) return t;  // no pull: NANs
  const auto seg = segment_rows(rows, s);
  if (seg.size() < 2) return t;
  auto sig = [&](std::size_t r) { return -seg[r].stress; };
  auto eps = [&](std::size_t r) { return -seg[r].strain; };
  std::size_t peak = 0;
  for (std::size_t r = 1; r < seg.size(); ++r)
    if (sig(r) > sig(peak)) peak = r;
  t.f_t = sig(peak);
  t.eps_t_peak = eps(peak);
  if (!(t.f_t > 0)) return t;
  // E_t: least squares before the peak, 10-40 % of f_t.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t r = 0; r < peak; ++r) {
    if (sig(r) < 0.1 * t.f_t || sig(r) > 0.4 * t.f_t) continue;
    sx += eps(r); sy += sig(r); sxx += eps(r) * eps(r); sxy += eps(r) * sig(r);
    ++n;
  }
  if (n >= 3) t.E_t = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  // Work per unit volume, to the first fall below cutoff * f_t after the peak.
  double work = 0, work_to_peak = 0;
  t.eps_t_end = eps(seg.size() - 1);
  for (std::size_t r = 1; r < seg.size(); ++r) {
    if (r > peak && sig(r) < cutoff * t.f_t) {
      const double level = cutoff * t.f_t;
      const double u = (sig(r - 1) - level) / (sig(r - 1) - sig(r));  // (sig(r-1) >= level > sig(r))
      const double e = eps(r - 1) + u * (eps(r) - eps(r - 1));
      work += 0.5 * (sig(r - 1) + level) * (e - eps(r - 1));
      t.eps_t_end = e;
      t.softened = true;
      break;
    }
    work += 0.5 * (sig(r - 1) + sig(r)) * (eps(r) - eps(r - 1));
    if (r == peak) work_to_peak = work;
  }
  t.G_F = height0 * work;
  t.G_F_post_peak = height0 * (work - work_to_peak);
  return t;
}

}  // namespace bdem
