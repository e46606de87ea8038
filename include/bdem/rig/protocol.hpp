#pragma once
// Loading protocols as data (MODEL.md 4). A protocol is a list of segments:
//     load_to_strain <eps>        compress until the axial strain reaches eps
//     unload_to_stress <sigma>    decompress until the axial stress falls to sigma
//     hold <seconds>              keep the platen still
// Compression is positive (concrete convention): strains and stresses of
// the rig are positive in compression. Stresses in the text form take an
// optional unit, Pa (default) or MPa. Lines starting with '#' are comments.
// Monotonic loading is one load_to_strain segment.
#include <bdem/core/error.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace bdem {

enum class SegmentKind { load_to_strain, unload_to_stress, hold };

inline const char* to_string(SegmentKind k) {
  switch (k) {
    case SegmentKind::load_to_strain: return "load_to_strain";
    case SegmentKind::unload_to_stress: return "unload_to_stress";
    case SegmentKind::hold: return "hold";
  }
  return "unknown";
}

struct Segment {
  SegmentKind kind = SegmentKind::load_to_strain;
  double target = 0;  // strain, stress [Pa] or duration [s]
  friend bool operator==(const Segment&, const Segment&) = default;
};

struct Protocol {
  std::vector<Segment> segments;

  static Protocol monotonic(double final_strain) {
    Protocol p;
    p.segments.push_back({SegmentKind::load_to_strain, final_strain});
    p.validate("monotonic protocol");
    return p;
  }

  // The usual increasing-amplitude cyclic test: load to each envelope
  // strain (multiples of the strain at peak eps_c), unload to sigma_min,
  // reload to the next; the last load segment is not unloaded.
  static Protocol cyclic(double eps_c, const std::vector<double>& multiples, double sigma_min) {
    require_positive(eps_c, "cyclic protocol eps_c");
    require(!multiples.empty(), "cyclic protocol multiples", multiples.size(), "must not be empty");
    Protocol p;
    for (std::size_t k = 0; k < multiples.size(); ++k) {
      p.segments.push_back({SegmentKind::load_to_strain, multiples[k] * eps_c});
      if (k + 1 < multiples.size()) p.segments.push_back({SegmentKind::unload_to_stress, sigma_min});
    }
    p.validate("cyclic protocol");
    return p;
  }

  // Load targets increase strictly; unload targets are >= 0; holds > 0.
  void validate(const std::string& where) const {
    require(!segments.empty(), where + " segments", segments.size(), "must not be empty");
    double last = 0;
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const auto& s = segments[k];
      const std::string field = detail::concat(where, " segment ", k + 1, " (", to_string(s.kind), ")");
      switch (s.kind) {
        case SegmentKind::load_to_strain:
          require(std::isfinite(s.target) && s.target > last, field, s.target,
                  detail::concat("the strain target must exceed the previous one (", last, ")"));
          require(s.target < 0.5, field, s.target, "a strain above 0.5 is not a concrete test");
          last = s.target;
          break;
        case SegmentKind::unload_to_stress:
          require_non_negative(s.target, field);
          break;
        case SegmentKind::hold:
          require_positive(s.target, field);
          break;
      }
    }
  }

  std::string to_text() const {
    std::ostringstream out;
    out.precision(17);
    out << "# bdem loading protocol: compression positive; stress in Pa, hold in s\n";
    for (const auto& s : segments) out << to_string(s.kind) << ' ' << s.target << '\n';
    return out.str();
  }

  static Protocol parse(std::istream& in, const std::string& name) {
    Protocol p;
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      std::istringstream words(line);
      std::string kind, unit, extra;
      double value = 0;
      const std::string where = detail::concat(name, ":", number);
      if (!(words >> kind))
        throw Error(where + ": expected '<segment> <value>'");
      if (!(words >> value))
        throw Error(detail::concat(where, ": expected a number after '", kind, "'"));
      Segment s;
      if (kind == "load_to_strain") s.kind = SegmentKind::load_to_strain;
      else if (kind == "unload_to_stress") s.kind = SegmentKind::unload_to_stress;
      else if (kind == "hold") s.kind = SegmentKind::hold;
      else
        throw Error(detail::concat(where, ": unknown segment '", kind,
                                   "'; expected load_to_strain, unload_to_stress or hold"));
      s.target = value;
      if (words >> unit) {
        if (s.kind == SegmentKind::unload_to_stress && unit == "MPa") s.target *= 1e6;
        else if (!(s.kind == SegmentKind::unload_to_stress && unit == "Pa") &&
                 !(s.kind == SegmentKind::hold && unit == "s"))
          throw Error(detail::concat(where, ": unit '", unit, "' not allowed for ", kind,
                                     " (stress: Pa or MPa; hold: s; strain: none)"));
      }
      if (words >> extra) throw Error(detail::concat(where, ": unexpected '", extra, "' after the value"));
      p.segments.push_back(s);
    }
    p.validate(name);
    return p;
  }

  static Protocol read(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw Error("protocol file " + path + ": cannot be opened");
    return parse(in, path);
  }
};

}  // namespace bdem
