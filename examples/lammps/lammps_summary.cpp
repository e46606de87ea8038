// lammps_summary: summary.json of a strainer curve (lmp_bdem's or bdem's
// curve.csv): E, f_c, eps_c and the descending branch as bdem's rig and
// calibration compute them (calibrate/targets.hpp, monotonic_response),
// and the bond counts at the peak.
//
//   lammps_summary CURVE.csv > summary.json
#include <bdem/calibrate/targets.hpp>
#include <bdem/core/error.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv) try {
  if (argc != 2) throw bdem::Error("usage: lammps_summary CURVE.csv > summary.json");
  std::ifstream in(argv[1]);
  if (!in) throw bdem::Error(std::string("cannot read ") + argv[1]);
  // 1. The rows: strain and stress, the bond counts (bonds, broken).
  std::string line;
  std::vector<std::string> header;
  std::vector<bdem::CurveRow> rows;
  std::vector<double> bonds, broken;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (header.empty()) {
      header = cells;
      continue;
    }
    auto cell = [&](const char* name) -> double {
      for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k)
        if (header[k] == name) return std::stod(cells[k]);
      return NAN;
    };
    bdem::CurveRow r;
    r.strain = cell("strain");
    r.stress = cell("stress");
    rows.push_back(r);
    bonds.push_back(cell("bonds"));
    broken.push_back(cell("broken"));
  }
  if (rows.size() < 3) throw bdem::Error(std::string(argv[1]) + ": fewer than 3 rows");
  // 2. The response (first loading only: one segment).
  const auto m = bdem::monotonic_response(rows);
  std::size_t peak = 0;
  for (std::size_t k = 0; k < rows.size(); ++k)
    if (rows[k].stress > rows[peak].stress) peak = k;
  auto num = [](double x) {
    char b[40];
    std::snprintf(b, sizeof b, std::isfinite(x) ? "%.10g" : "null", x);
    return std::string(b);
  };
  std::printf("{\n  \"E\": %s,\n  \"f_c\": %s,\n  \"eps_c\": %s,\n  \"stress_1_5\": %s,\n  \"stress_2\": %s,\n"
              "  \"bonds\": %s,\n  \"broken_at_peak\": %s,\n  \"rows\": %zu\n}\n",
              num(m.E).c_str(), num(m.f_c).c_str(), num(m.eps_c).c_str(), num(m.stress_1_5).c_str(),
              num(m.stress_2).c_str(), num(bonds.front()).c_str(), num(broken[peak]).c_str(), rows.size());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "lammps_summary: %s\n", e.what());
  return 1;
}
