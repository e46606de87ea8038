#pragma once
// Loading protocols as data (MODEL.md 4). A protocol is a list of segments:
//     load_to_strain <eps>        compress until the axial strain reaches eps
//     unload_to_stress <sigma>    decompress until the axial stress falls to sigma
//     hold <seconds>              keep the platen still
//     pull_to_strain <eps_t>      pull the (glued) ends apart until the axial
//                                 strain reaches -eps_t (eps_t > 0: the tensile
//                                 strain, elongation / H0)
// Compression is positive (concrete convention): strains and stresses of
// the rig are positive in compression, so a pull drives them negative; the
// pull target alone is written as a positive tensile strain. Stresses in
// the text form take an optional unit, Pa (default) or MPa. Lines starting
// with '#' are comments. Monotonic loading is one load_to_strain segment,
// a direct tension test one pull_to_strain segment (the rig glues the end
// layers to the platens when the protocol pulls, rig/compression_rig.hpp).
// Load targets never fall: each exceeds the previous load target or, for
// cycles repeated to one strain, equals it.
#include <bdem/core/error.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace bdem {

enum class SegmentKind { load_to_strain, unload_to_stress, hold, pull_to_strain };

inline const char* to_string(SegmentKind k) {
  switch (k) {
    case SegmentKind::load_to_strain: return "load_to_strain";
    case SegmentKind::unload_to_stress: return "unload_to_stress";
    case SegmentKind::hold: return "hold";
    case SegmentKind::pull_to_strain: return "pull_to_strain";
  }
  return "unknown";
}

struct Segment {
  SegmentKind kind = SegmentKind::load_to_strain;
  double target = 0;  // strain, stress [Pa], duration [s] or tensile strain (pull, > 0)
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
  // reload to the next; the last load segment is not unloaded. The
  // envelope strains must increase strictly.
  static Protocol cyclic(double eps_c, const std::vector<double>& multiples, double sigma_min) {
    require_positive(eps_c, "cyclic protocol eps_c");
    require(!multiples.empty(), "cyclic protocol multiples", multiples.size(), "must not be empty");
    Protocol p;
    for (std::size_t k = 0; k < multiples.size(); ++k) {
      p.segments.push_back({SegmentKind::load_to_strain, multiples[k] * eps_c});
      if (k + 1 < multiples.size()) p.segments.push_back({SegmentKind::unload_to_stress, sigma_min});
    }
    p.validate("cyclic protocol", false);
    return p;
  }

  // Cycles of constant amplitude (Karsan & Jirsa 1969, "cycles to a
  // constant strain"): `cycles` times load to multiple * eps_c and unload to
  // sigma_min, then reload once more to the same strain, so that every
  // loop closes (cycles.hpp finds `cycles` cycles; the reload of cycle k
  // crosses its unloading branch at the common point, and the common points
  // of the repeated cycles fall to the stability point). 2 cycles + 1
  // segments.
  static Protocol repeated(double eps_c, double multiple, std::size_t cycles, double sigma_min) {
    require_positive(eps_c, "repeated protocol eps_c");
    require_positive(multiple, "repeated protocol multiple");
    require(cycles >= 1 && cycles <= 10000, "repeated protocol cycles", cycles, "must lie in [1, 10000]");
    Protocol p;
    for (std::size_t k = 0; k < cycles; ++k) {
      p.segments.push_back({SegmentKind::load_to_strain, multiple * eps_c});
      p.segments.push_back({SegmentKind::unload_to_stress, sigma_min});
    }
    p.segments.push_back({SegmentKind::load_to_strain, multiple * eps_c});
    p.validate("repeated protocol");
    return p;
  }

  // A direct tension test: pull the glued ends apart to the tensile strain
  // final_strain (> 0: elongation / H0).
  static Protocol direct_tension(double final_strain) {
    Protocol p;
    p.segments.push_back({SegmentKind::pull_to_strain, final_strain});
    p.validate("direct tension protocol");
    return p;
  }

  // A tension-compression reversal of the whole specimen: pull to the
  // tensile strain tensile_strain (past the tensile peak: a crack opens),
  // then compress to the (compressive) strain compressive_strain (the
  // crack closes and the sample bears again).
  static Protocol tension_compression(double tensile_strain, double compressive_strain) {
    Protocol p;
    p.segments.push_back({SegmentKind::pull_to_strain, tensile_strain});
    p.segments.push_back({SegmentKind::load_to_strain, compressive_strain});
    p.validate("tension-compression protocol");
    return p;
  }

  // Whether a segment pulls: the rig then glues the end layers to the platens.
  bool pulls() const {
    for (const auto& s : segments)
      if (s.kind == SegmentKind::pull_to_strain) return true;
    return false;
  }

  // Load targets never fall and stay below 0.5 (with `repeats` false they
  // increase strictly: an envelope test); unload targets are finite and
  // >= 0; holds are finite and > 0; pull targets (tensile strains) are
  // finite, > 0 and below 0.5.
  void validate(const std::string& where, bool repeats = true) const {
    require(!segments.empty(), where + " segments", segments.size(), "must not be empty");
    double last = 0;
    for (std::size_t k = 0; k < segments.size(); ++k)
      check_segment(segments[k], last,
                    detail::concat(where, " segment ", k + 1, " (", to_string(segments[k].kind), ")"),
                    repeats);
  }

  // One segment after the load target `last` (updated); `field` names it.
  // `repeats`: a load target may equal the previous one (not the first).
  static void check_segment(const Segment& s, double& last, const std::string& field, bool repeats = true) {
    switch (s.kind) {
      case SegmentKind::load_to_strain:
        require(std::isfinite(s.target) && (s.target > last || (repeats && last > 0 && s.target == last)),
                field, s.target,
                detail::concat("the strain target must exceed the previous one (", last, ")",
                               repeats && last > 0 ? " or equal it (repeated cycles)" : ""));
        require(s.target < 0.5, field, s.target, "a strain above 0.5 is not a concrete test");
        last = s.target;
        break;
      case SegmentKind::unload_to_stress:
        require_non_negative(s.target, field);
        break;
      case SegmentKind::hold:
        require_positive(s.target, field);
        break;
      case SegmentKind::pull_to_strain:
        require(std::isfinite(s.target) && s.target > 0, field, s.target,
                "the tensile strain (elongation / H0) must be > 0 (written positive; the rig's "
                "strain, compression positive, then falls to minus it)");
        require(s.target < 0.5, field, s.target, "a tensile strain above 0.5 is not a concrete test");
        break;
      default:
        require(false, field, int(s.kind), "unknown segment kind");
    }
  }

  std::string to_text() const {
    std::ostringstream out;
    out.precision(17);
    out << "# bdem loading protocol: compression positive; stress in Pa, hold in s; pull: tensile strain\n";
    for (const auto& s : segments) out << to_string(s.kind) << ' ' << s.target << '\n';
    return out.str();
  }

  // Reads the text form; every error names `name`, the line and what was
  // expected. A '#' starts a comment (a whole line or after the value);
  // blank lines are skipped; Windows line endings are read.
  static Protocol parse(std::istream& in, const std::string& name) {
    static constexpr const char* form =
        "expected '<segment> <value> [unit]' with segment load_to_strain <strain>, "
        "pull_to_strain <tensile strain>, unload_to_stress <stress> [Pa|MPa] or hold <seconds> [s]";
    Protocol p;
    std::string line;
    std::size_t number = 0;
    double last = 0;
    while (std::getline(in, line)) {
      ++number;
      const std::string where = detail::concat(name, ":", number);
      if (line.find('\0') != std::string::npos)
        throw Error(where + ": NUL byte inside the line; expected a text file");
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      std::vector<std::string> words;
      {
        std::size_t k = 0;
        while (k < line.size()) {
          while (k < line.size() && is_blank(line[k])) ++k;
          if (k == line.size()) break;
          std::size_t e = k;
          while (e < line.size() && !is_blank(line[e])) ++e;
          words.emplace_back(line, k, e - k);
          k = e;
        }
      }
      if (words.empty()) continue;
      Segment s;
      const std::string& kind = words[0];
      if (kind == "load_to_strain") s.kind = SegmentKind::load_to_strain;
      else if (kind == "unload_to_stress") s.kind = SegmentKind::unload_to_stress;
      else if (kind == "hold") s.kind = SegmentKind::hold;
      else if (kind == "pull_to_strain") s.kind = SegmentKind::pull_to_strain;
      else
        throw Error(detail::concat(where, ": unknown segment '", shorten(kind), "'; ", form));
      if (words.size() < 2)
        throw Error(detail::concat(where, ": expected a number after '", kind, "'"));
      // The value, and a unit written either apart ("0.5 MPa") or glued on ("0.5MPa").
      const std::string& text = words[1];
      const char* first = text.data();
      const char* end = text.data() + text.size();
      if (first != end && *first == '+' && end - first > 1 && first[1] != '-' && first[1] != '+')
        ++first;
      double value = 0;
      const auto res = std::from_chars(first, end, value);
      if (res.ec != std::errc() || res.ptr == first)
        throw Error(detail::concat(where, ": '", shorten(text), "' after '", kind,
                                   "' is not a number; expected a finite number"));
      if (!std::isfinite(value))
        throw Error(detail::concat(where, ": value '", shorten(text), "' of ", kind,
                                   ": expected a finite number"));
      std::string unit(res.ptr, end);
      std::size_t next = 2;
      if (unit.empty() && words.size() > 2) unit = words[next++];
      if (words.size() > next)
        throw Error(detail::concat(where, ": unexpected '", shorten(words[next]),
                                   "' after the value; ", form));
      s.target = value;
      if (!unit.empty()) {
        if (s.kind == SegmentKind::unload_to_stress && unit == "MPa") s.target *= 1e6;
        else if (!(s.kind == SegmentKind::unload_to_stress && unit == "Pa") &&
                 !(s.kind == SegmentKind::hold && unit == "s"))
          throw Error(detail::concat(where, ": unit '", shorten(unit), "' not allowed for ", kind,
                                     " (stress: Pa or MPa; hold: s; strain: none)"));
      }
      check_segment(s, last, detail::concat(where, ": segment ", p.segments.size() + 1, " (", kind, ")"));
      p.segments.push_back(s);
    }
    if (in.bad()) throw Error(name + ": read failed");
    if (p.segments.empty())
      throw Error(detail::concat(name, ": no segments (", number == 0 ? "empty file" : "only comments",
                                 "); ", form, ", one per line"));
    p.validate(name);
    return p;
  }

  static Protocol read(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
      throw Error("protocol file " + path + ": is a directory; expected a protocol text file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("protocol file " + path + ": cannot be opened (no such file?)");
    return parse(in, path);
  }

private:
  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
  static std::string shorten(const std::string& s) {
    std::string t = s.substr(0, 40);
    for (char& c : t)
      if (static_cast<unsigned char>(c) < 0x20) c = '?';
    return s.size() > 40 ? t + "..." : t;
  }
};

}  // namespace bdem
