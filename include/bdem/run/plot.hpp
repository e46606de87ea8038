#pragma once
// The stress-strain plot of a compression run (docs/RUNS.md):
// stress_strain.gp beside curve.csv, and stress_strain.png drawn from it
// when gnuplot is there (a note otherwise; the run does not depend on it).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace bdem {

// `title`: "Cyclic", "Monotonic", ...; `kind`: the same in the script's
// first comment line ("cyclic test").
inline void write_stress_strain_plot(const std::filesystem::path& folder, const std::string& title,
                                     const std::string& kind) {
  const std::filesystem::path script = folder / "stress_strain.gp";
  std::ofstream g(script);
  g << "# Draws stress_strain.png from curve.csv (gnuplot " << kind
    << " test; compression positive)\n"
       "set terminal pngcairo size 1000,700 enhanced font 'DejaVu Sans,12'\n"
       "set output 'stress_strain.png'\n"
       "set datafile separator ','\n"
       "set key autotitle columnhead top right\n"
       "set xlabel 'axial strain [10^{-3}]'\nset ylabel 'axial stress [MPa]'\n"
       "set grid\n"
       "set title '" << title << " compression (bdem)'\n"
       "# The lateral strain of the mid-height mantle grows without bound once\n"
       "# fragments leave the sample: the axis spans the axial strain both ways.\n"
       "stats 'curve.csv' using ($5*1e3) skip 1 nooutput name 'axial'\n"
       "set xrange [-1.05*axial_max:1.05*axial_max]\n"
       "plot 'curve.csv' using ($5*1e3):($6/1e6) with lines lw 2 lc rgb '#1f4e9c' title 'axial', \\\n"
       "     'curve.csv' using (-$7*1e3):($6/1e6) with lines lw 1 lc rgb '#c0504d' title 'lateral (expansion, negative; clipped)'\n";
  g.close();
  if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) {
    const std::string cmd = "cd '" + folder.string() + "' && gnuplot stress_strain.gp";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "warning: gnuplot failed on %s\n", script.c_str());
  } else {
    std::fprintf(stderr, "note: gnuplot not found; run 'gnuplot stress_strain.gp' in %s\n", folder.c_str());
  }
}

}  // namespace bdem
