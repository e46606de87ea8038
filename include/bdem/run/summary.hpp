#pragma once
// What a compression run's curve shows, for its summary (docs/RUNS.md):
// the cycles (cycles.csv), the monotonic response (E, nu, f_c, eps_c, the
// descending branch), the worst energy balance and quasi-static indicator,
// and for a protocol that pulls the direct tension response; and the line
// a driver ends with. concrete/summary_json.hpp writes summary.json from it.
#include <bdem/calibrate/targets.hpp>
#include <bdem/io/csv.hpp>
#include <bdem/rig/curve.hpp>
#include <bdem/rig/cycles.hpp>
#include <bdem/rig/protocol.hpp>
#include <bdem/rig/tension.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace bdem {

struct CompressionRunResult {
  std::vector<CycleRecord> cycles;
  MonotonicResponse response;
  // |energy balance error| / external work, where the work exceeds 5 % of
  // its final value; kinetic / elastic energy past 0.2 eps_c.
  double energy_balance_error_max = 0, quasi_static_indicator_max = 0;
  std::optional<TensionResponse> tension;  // a protocol that pulls
};

// `height0`: the rig's H0 [m]; `eps_c`: the nominal strain at peak.
inline CompressionRunResult analyse_compression_run(const std::vector<CurveRow>& rows, const Protocol& protocol,
                                                    double height0, double eps_c) {
  CompressionRunResult r;
  r.cycles = analyse_cycles(rows);
  r.response = monotonic_response(rows);
  for (const auto& row : rows) {
    if (row.external_work > 0.05 * rows.back().external_work)
      r.energy_balance_error_max =
          std::max(r.energy_balance_error_max, std::abs(row.balance_error) / row.external_work);
    if (row.strain > 0.2 * eps_c) r.quasi_static_indicator_max = std::max(r.quasi_static_indicator_max, row.quasi_static);
  }
  if (protocol.pulls()) r.tension = tension_response(rows, protocol, height0);
  return r;
}

// cycles.csv, whole or not at all (a temporary renamed into place).
inline void write_cycles_csv(const std::filesystem::path& path, const std::vector<CycleRecord>& cycles) {
  const std::filesystem::path part = path.string() + ".part";
  CsvWriter w(part, cycle_columns());
  for (const auto& c : cycles) w.row(std::span<const double>(cycle_values(c)));
  w.close();
  std::filesystem::rename(part, path);
}

// "done: N steps in T s (...); E ..., nu ..., f_c ..., eps_c ...; k cycles;
// energy balance error <= x %; outputs in DIR", and for a stopped run how
// to continue it.
inline void print_run_end(const CompressionRunResult& r, bool stopped, std::uint64_t steps, std::size_t particles,
                          double wall_seconds, const std::filesystem::path& out, const char* program) {
  if (r.tension) {
    const auto& t = *r.tension;
    std::printf("tension: f_t %.3f MPa at eps_t %.3e, E_t %.2f GPa, G_F %.4g N/m (post-peak %.4g)%s\n",
                t.f_t / 1e6, t.eps_t_peak, t.E_t / 1e9, t.G_F, t.G_F_post_peak,
                t.softened ? "" : " (the stress did not fall below 1 % of f_t: a lower bound)");
  }
  const auto& p = r.response;
  std::printf("%s: %llu steps in %.1f s (%.3g particle-steps/s); E %.2f GPa, nu %.3f, f_c %.2f MPa, "
              "eps_c %.3e; %zu cycles; energy balance error <= %.2g %%; outputs in %s\n",
              stopped ? "interrupted" : "done", (unsigned long long)steps, wall_seconds,
              double(steps) * double(particles) / wall_seconds, p.E / 1e9, p.nu, p.f_c / 1e6, p.eps_c,
              r.cycles.size(), 100 * r.energy_balance_error_max, out.c_str());
  if (stopped) std::printf("continue with: %s --resume %s\n", program, out.c_str());
}

}  // namespace bdem
