#pragma once
// The options of a packing (the make_packing driver's command line and
// its parameter files) into PackingSettings: the preset, the domain, the
// grading (a Fuller curve or a table file), the mix and the densification
// knobs; Eq. 1's gamma and lambda_b for the bond statistics. Lengths in m.
// A parameter file holds the same options, one per line without the
// leading "--" ("diameter 50e-3"), '#' starting a comment (files it names
// are relative to its folder); options apply in order, so those after
// --params override it, and --preset resets the mix to the preset. Every
// malformed option is a bdem::Error naming it (and the file and line).
#include <bdem/core/error.hpp>
#include <bdem/packing/domain.hpp>
#include <bdem/packing/generator.hpp>
#include <bdem/packing/grading.hpp>
#include <bdem/packing/packing.hpp>

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace bdem {

struct PackingOptions {
  PackingSettings<double> settings = default_packing_settings<double>();
  std::string out;
  std::string preset = "default";
  std::string domain_kind;  // empty: the preset's
  double diameter = 0, height = 0, lx = 0, ly = 0, lz = 0;
  double aggregate_min = 0, aggregate_max = 0, fuller_exponent = 0.5;
  int sieve_intervals = 4;
  bool fuller_changed = false;
  std::string grading_file;
  double gamma = 0.3, lambda_b = 1.0;  // Eq. 1; the concrete model's default (concrete.hpp)
  bool bond = true;
  double profile = 0;  // > 0: print the solid fraction along z in slabs of about this height
};

inline void packing_usage() {
  std::printf(
      "usage: make_packing --out FILE [options]\n"
      "  Generates a packing of aggregate and mortar spheres (MODEL.md 5), bonds it by Eq. 1,\n"
      "  writes x y z r phase per line with a '#' header, and prints its statistics.\n"
      "  With --out only: the default sample (40 x 80 mm cylinder, ~3,300 particles).\n"
      "options (lengths in m):\n"
      "  --out FILE                 packing file to write (required)\n"
      "  --params FILE              options from a file, one 'name value' per line\n"
      "  --preset default|paper     default: 40 x 80 mm; paper: 100 x 200 mm, 4.75-10 mm aggregates,\n"
      "                             mortar radius 0.6-1.2 mm (~106,000 particles)\n"
      "  --domain cylinder|prism    sample shape\n"
      "  --diameter D --height H    cylinder (axis z, base at z = 0)\n"
      "  --lx A --ly B --lz C       prism [0,A] x [0,B] x [0,C]\n"
      "  --aggregate-min D --aggregate-max D   aggregate diameters of the Fuller curve\n"
      "  --fuller-exponent N        exponent of the Fuller/Talbot curve (0.5)\n"
      "  --sieve-intervals K        sieves of the Fuller table (4 intervals)\n"
      "  --grading FILE             grading table instead: 'size passing' per line (m, 0..1)\n"
      "  --aggregate-fraction F     aggregate volume / sample volume\n"
      "  --mortar-rmin R --mortar-rmax R       mortar radii\n"
      "  --solid-fraction F         target solid fraction (all particles)\n"
      "  --seed N                   random seed\n"
      "  --gamma G                  Eq. 1 interaction range for the bond statistics (0.3)\n"
      "  --lambda-b L               bond radius / smaller radius (1)\n"
      "  --no-bonds                 skip bonding (statistics without bonds)\n"
      "  --profile W                print the solid fraction along z in slabs of about W\n"
      "  --end-layer-coverage C     share of each end face covered by the mortar placed on it (0.7)\n"
      "  --placement-fraction F --growth-rate G --growth-overlap O --relaxation-step B\n"
      "  --relaxation-momentum M --verlet-skin K --max-iterations N --stall-iterations N\n"
      "                             densification knobs (docs/PACKING.md)\n");
}

namespace detail {

inline double to_number(const std::string& option, const std::string& text) {
  double v;
  if (!parse_number(text, v))
    throw Error("option --" + option + " = '" + text + "': expected a number");
  return v;
}

inline std::uint64_t to_count(const std::string& option, const std::string& text) {
  std::uint64_t v = 0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size())
    throw Error("option --" + option + " = '" + text + "': expected a non-negative integer");
  return v;
}

}  // namespace detail

// A grading table: 'size passing' per line (sieve in m, passing fraction
// 0..1), '#' starting a comment.
inline GradingCurve<double> read_grading_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the grading table");
  GradingCurve<double> c;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::string a, b, extra;
    if (!(ls >> a)) continue;
    double size, passing;
    if (!(ls >> b) || (ls >> extra) || !parse_number(a, size) || !parse_number(b, passing))
      throw Error(path + ":" + std::to_string(number) +
                        ": expected 'size passing' (two numbers: sieve in m, passing fraction 0..1)");
    c.sieve.push_back(size);
    c.passing.push_back(passing);
  }
  c.validate(path);
  return c;
}

inline void apply_packing_option(PackingOptions& o, const std::string& name,
                                 const std::vector<std::string>& values);

// Options from a parameter file, one 'name value' per line.

inline void read_packing_params(PackingOptions& o, const std::string& path) {
  static int depth = 0;  // a file naming itself (or a cycle) would never end
  if (depth >= 8) throw Error(path + ": parameter files nested more than 8 deep");
  struct Guard {
    Guard() { ++depth; }
    ~Guard() { --depth; }
  } guard;
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the parameter file");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::string name, v;
    if (!(ls >> name)) continue;
    std::vector<std::string> values;
    while (ls >> v) values.push_back(v);
    // Files named in a parameter file are relative to its folder.
    if ((name == "params" || name == "grading") && values.size() == 1 &&
        std::filesystem::path(values[0]).is_relative())
      values[0] = (std::filesystem::path(path).parent_path() / values[0]).string();
    try {
      apply_packing_option(o, name, values);
    } catch (const Error& e) {
      throw Error(path + ":" + std::to_string(number) + ": " + e.what());
    }
  }
}

// One option ("diameter", {"50e-3"}), as on the command line without "--".
inline void apply_packing_option(PackingOptions& o, const std::string& name,
                                 const std::vector<std::string>& values) {
  auto one = [&]() -> const std::string& {
    if (values.size() != 1)
      throw Error("option --" + name + ": expected one value, found " +
                        std::to_string(values.size()));
    return values[0];
  };
  auto num = [&]() { return detail::to_number(name, one()); };
  auto& s = o.settings;
  auto& d = s.densify;
  if (name == "out") o.out = one();
  else if (name == "params") read_packing_params(o, one());
  else if (name == "preset") {
    o.preset = one();
    if (o.preset == "default") s = default_packing_settings<double>();
    else if (o.preset == "paper") s = paper_packing_settings<double>();
    else throw Error("option --preset = '" + o.preset + "': expected default or paper");
  } else if (name == "domain") {
    o.domain_kind = one();
    if (o.domain_kind != "cylinder" && o.domain_kind != "prism")
      throw Error("option --domain = '" + o.domain_kind + "': expected cylinder or prism");
  } else if (name == "diameter") o.diameter = num();
  else if (name == "height") o.height = num();
  else if (name == "lx") o.lx = num();
  else if (name == "ly") o.ly = num();
  else if (name == "lz") o.lz = num();
  else if (name == "aggregate-min") { o.aggregate_min = num(); o.fuller_changed = true; }
  else if (name == "aggregate-max") { o.aggregate_max = num(); o.fuller_changed = true; }
  else if (name == "fuller-exponent") { o.fuller_exponent = num(); o.fuller_changed = true; }
  else if (name == "sieve-intervals") { o.sieve_intervals = int(detail::to_count(name, one())); o.fuller_changed = true; }
  else if (name == "grading") o.grading_file = one();
  else if (name == "aggregate-fraction") s.aggregate_fraction = num();
  else if (name == "mortar-rmin") s.mortar.r_min = num();
  else if (name == "mortar-rmax") s.mortar.r_max = num();
  else if (name == "solid-fraction") s.solid_fraction = num();
  else if (name == "seed") s.seed = detail::to_count(name, one());
  else if (name == "gamma") o.gamma = num();
  else if (name == "lambda-b") o.lambda_b = num();
  else if (name == "profile") {
    o.profile = num();
    if (!(o.profile > 0)) throw Error("option --profile: expected a slab height > 0 (m)");
  }
  else if (name == "no-bonds") {
    if (!values.empty()) throw Error("option --no-bonds takes no value");
    o.bond = false;
  } else if (name == "placement-fraction") d.placement_fraction = num();
  else if (name == "end-layer-coverage") d.end_layer_coverage = num();
  else if (name == "growth-rate") d.growth_rate = num();
  else if (name == "growth-overlap") d.growth_overlap = num();
  else if (name == "relaxation-step") d.step = num();
  else if (name == "relaxation-momentum") d.momentum = num();
  else if (name == "verlet-skin") d.skin = num();
  else if (name == "max-iterations") d.max_iterations = std::size_t(detail::to_count(name, one()));
  else if (name == "stall-iterations") d.stall_iterations = std::size_t(detail::to_count(name, one()));
  else throw Error("unknown option '--" + name + "' (see --help)");
}

// Takes the domain and grading options into the settings.
inline void finish_packing_options(PackingOptions& o) {
  auto& s = o.settings;
  const std::string kind = o.domain_kind.empty() ? s.domain.kind : o.domain_kind;
  if (kind == "cylinder") {
    const bool keep = s.domain.kind == "cylinder";
    const double dia = o.diameter > 0 || !keep ? o.diameter : s.domain.get("diameter");
    const double h = o.height > 0 || !keep ? o.height : s.domain.get("height");
    if (o.lx != 0 || o.ly != 0 || o.lz != 0)
      throw Error("options --lx/--ly/--lz: given for a cylinder (use --diameter, --height)");
    if (!(dia > 0) || !(h > 0))
      throw Error("cylinder: --diameter and --height must both be given and > 0");
    s.domain = DomainSpec<double>::cylinder(dia, h);
  } else {
    const bool keep = s.domain.kind == "prism";
    const double a = o.lx > 0 || !keep ? o.lx : s.domain.get("length_x");
    const double b = o.ly > 0 || !keep ? o.ly : s.domain.get("length_y");
    const double c = o.lz > 0 || !keep ? o.lz : s.domain.get("length_z");
    if (o.diameter != 0 || o.height != 0)
      throw Error("options --diameter/--height: given for a prism (use --lx, --ly, --lz)");
    if (!(a > 0) || !(b > 0) || !(c > 0))
      throw Error("prism: --lx, --ly and --lz must all be given and > 0");
    s.domain = DomainSpec<double>::prism(a, b, c);
  }
  if (!o.grading_file.empty()) {
    if (o.fuller_changed)
      throw Error("option --grading: given together with Fuller curve options");
    s.grading = read_grading_table(o.grading_file);
  } else if (o.fuller_changed) {
    const double dmin = o.aggregate_min > 0 ? o.aggregate_min : s.grading.min_size();
    const double dmax = o.aggregate_max > 0 ? o.aggregate_max : s.grading.max_size();
    if (o.aggregate_min < 0 || o.aggregate_max < 0)
      throw Error("options --aggregate-min/--aggregate-max: diameters must be > 0");
    s.grading = GradingCurve<double>::fuller(dmin, dmax, o.fuller_exponent, o.sieve_intervals);
  }
}

// The command line (--help prints the usage and exits); --out is required.
inline PackingOptions parse_packing_options(int argc, char** argv) {
  PackingOptions o;
  for (int k = 1; k < argc; ++k) {
    std::string a = argv[k];
    if (a == "--help" || a == "-h") {
      packing_usage();
      std::exit(0);
    }
    if (a.rfind("--", 0) != 0) throw Error("argument '" + a + "': expected an option (see --help)");
    const std::string name = a.substr(2);
    std::vector<std::string> values;
    const int wanted = name == "no-bonds" ? 0 : 1;
    for (int v = 0; v < wanted; ++v) {
      if (k + 1 >= argc) throw Error("option " + a + ": expected a value after it");
      values.push_back(argv[++k]);
    }
    apply_packing_option(o, name, values);
  }
  if (o.out.empty()) {
    packing_usage();
    throw Error("option --out: required (the packing file to write)");
  }
  finish_packing_options(o);
  return o;
}

}  // namespace bdem
