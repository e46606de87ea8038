#pragma once
// Per-cycle quantities of a cyclic compression curve (MODEL.md 4), computed
// from the curve rows alone, so that anyone can recompute them from
// curve.csv. Cycle k is: load segment 2k-2 (ends at the envelope point
// eps_un, sigma_un), unload segment 2k-1 (ends at sigma_min, strain eps_p),
// then the reload (segment 2k) up to eps_un again.
//   E_un = (sigma_un - sigma_p) / (eps_un - eps_p)    unloading secant
//   E_re = (sigma_re - sigma_p) / (eps_un - eps_p)    reloading secant,
//          sigma_re = stress when reloading meets eps_un again (a reload
//          that ends at the same strain target, repeated cycles: at its end)
//   loop_energy = closed integral of sigma d eps from the unloading point
//          back to eps_un [J/m^3] (energy dissipated per unit volume).
#include <bdem/rig/curve.hpp>

#include <cmath>
#include <vector>

namespace bdem {

struct CycleRecord {
  std::size_t cycle = 0;
  double eps_un = 0, sigma_un = 0;
  double eps_p = 0, sigma_p = 0;
  double E_un = 0;
  double E_re = NAN, sigma_re = NAN;  // NAN when the reload never reached eps_un
  double loop_energy = NAN;
  double dissipated = NAN;            // damage + friction + damping over the loop [J]
};

inline std::vector<std::string> cycle_columns() {
  return {"cycle", "eps_un", "sigma_un", "eps_p", "sigma_p", "E_un", "E_re", "sigma_re",
          "loop_energy", "dissipated"};
}
inline std::vector<double> cycle_values(const CycleRecord& c) {
  return {double(c.cycle), c.eps_un, c.sigma_un, c.eps_p, c.sigma_p, c.E_un, c.E_re,
          c.sigma_re, c.loop_energy, c.dissipated};
}

// Segment, strain, stress and the dissipation columns are all it needs;
// rows in time order, with a row at every segment change.
inline std::vector<CycleRecord> analyse_cycles(const std::vector<CurveRow>& rows) {
  std::vector<CycleRecord> out;
  auto dissipation = [](const CurveRow& r) {
    return r.damage_dissipated + r.friction_dissipated + r.damping_dissipated;
  };
  for (std::size_t k = 1;; ++k) {
    const std::size_t load = 2 * k - 2, unload = 2 * k - 1, reload = 2 * k;
    // Last row of the load segment and last row of the unload segment.
    // A cycle is complete once its reload has started.
    std::size_t end_load = rows.size(), end_unload = rows.size();
    bool reloaded = false;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (rows[r].segment == load) end_load = r;
      if (rows[r].segment == unload) end_unload = r;
      reloaded = reloaded || rows[r].segment == reload;
    }
    if (!reloaded || end_load == rows.size() || end_unload == rows.size() || end_unload < end_load) break;
    // The segment changes in the step after its last row: the turning
    // points are the first rows of the next segments.
    const std::size_t turn_un = std::min(end_load + 1, rows.size() - 1);
    const std::size_t turn_p = std::min(end_unload + 1, rows.size() - 1);
    CycleRecord c;
    c.cycle = k;
    c.eps_un = rows[turn_un].strain;
    c.sigma_un = rows[turn_un].stress;
    c.eps_p = rows[turn_p].strain;
    c.sigma_p = rows[turn_p].stress;
    c.E_un = (c.sigma_un - c.sigma_p) / (c.eps_un - c.eps_p);
    double area = 0;
    for (std::size_t r = turn_un + 1; r < rows.size(); ++r) {
      const auto& a = rows[r - 1];
      const auto& b = rows[r];
      // A reload to the strain of the unloading point (repeated cycles,
      // Protocol::repeated) ends where the load did, one step short of the
      // target like eps_un: it meets eps_un at its turning row, within 1 %
      // of the loop's strain range (extrapolated over the last two rows).
      const bool repeat_end = b.segment == reload + 1 && a.segment == reload && a.strain < c.eps_un &&
                              b.strain >= c.eps_un - 0.01 * (c.eps_un - c.eps_p);
      if (b.segment > reload && !repeat_end) break;
      // Reloading meets eps_un: interpolate the crossing and close the loop.
      if ((b.segment == reload && b.strain >= c.eps_un && a.strain < c.eps_un) || repeat_end) {
        const double t = (c.eps_un - a.strain) / (b.strain - a.strain);
        c.sigma_re = a.stress + t * (b.stress - a.stress);
        area += 0.5 * (a.stress + c.sigma_re) * (c.eps_un - a.strain);
        c.E_re = (c.sigma_re - c.sigma_p) / (c.eps_un - c.eps_p);
        c.loop_energy = area;  // net work per unit volume over the loop
        c.dissipated = dissipation(a) + t * (dissipation(b) - dissipation(a)) - dissipation(rows[turn_un]);
        break;
      }
      area += 0.5 * (a.stress + b.stress) * (b.strain - a.strain);
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace bdem
