#pragma once
// The plain-text packing format (MODEL.md 5), version 1.
//
//   # bdem-packing-text 1
//   # units: m
//   # columns: x y z r phase
//   # domain: cylinder diameter 0.040000000000000001 height 0.080000000000000002
//   # phases: aggregate mortar
//   # seed: 1
//   # setting: aggregate_volume_fraction 0.375
//   # setting: ...                       (generator settings, one per line)
//   # comment: ...                       (optional free text, kept)
//   # particles: 3296
//   0.0012345678901234567 -0.0098765432109876543 0.050000000000000003 0.0011 1
//   ...
//
// Every header line starts with '#', there are no blank lines, and each
// particle line is five columns separated by single spaces: x y z r in m
// ('%.17g', so every double survives a round trip bit for bit) and the
// phase as an index into the "phases" list. So a file reads in YADE with
// ymport.text() / ymport.textExt(format='x_y_z_r') (extra columns are
// ignored; no header line starts with the word "#format"), and in any
// code that skips '#' lines and reads four numbers. Writing, reading and
// writing again gives the same bytes.
//
// The reader throws bdem::Error naming the file, the line number and what
// was expected. It reads Windows line endings (one '\r' before each '\n')
// and refuses: a byte order mark, a stray '\r' or a NUL inside a line, a
// header field given twice, names with '#' (the writer could not write
// them back), more particle lines than declared, and two particles with
// the same centre (no contact normal; overlaps are allowed: generated
// packings overlap slightly by design).
#include <bdem/core/error.hpp>
#include <bdem/packing/domain.hpp>
#include <bdem/packing/packing.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace bdem {

namespace detail {

inline std::vector<std::string_view> split_spaces(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t k = 0;
  while (k < line.size()) {
    while (k < line.size() && (line[k] == ' ' || line[k] == '\t')) ++k;
    if (k == line.size()) break;
    std::size_t e = k;
    while (e < line.size() && line[e] != ' ' && line[e] != '\t') ++e;
    out.push_back(line.substr(k, e - k));
    k = e;
  }
  return out;
}

inline bool valid_token(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '#') return false;
  return true;
}

// A number field of the packing text: parse_number, but no sign after the
// optional '+' ("+-1" is not a number).
inline bool parse_packing_number(std::string_view s, double& out) {
  if (s.size() >= 2 && s[0] == '+' && (s[1] == '+' || s[1] == '-')) return false;
  return parse_number(s, out);
}

// A field or line for an error message: quoted, cut at 60 characters, on one line.
inline std::string quote_field(std::string_view s) {
  std::string t(s.substr(0, 60));
  for (char& c : t)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  return "'" + t + (s.size() > 60 ? "...'" : "'");
}

// Columns 1-4 of a sphere line, x y z r, into v: finite numbers, r > 0.
// Returns what is wrong (empty when nothing), for the reader's own error.
inline std::string sphere_columns(const std::vector<std::string_view>& t, double (&v)[4]) {
  static const char* names[] = {"x", "y", "z", "r"};
  for (std::size_t c = 0; c < 4; ++c)
    if (!parse_packing_number(t[c], v[c]) || !std::isfinite(v[c]))
      return concat("column ", c + 1, " (", names[c], ") = ", quote_field(t[c]),
                    ": expected a finite number");
  if (!(v[3] > 0)) return concat("column 4 (r) = ", quote_field(t[3]), ": expected a radius > 0");
  return {};
}

// Particle index order by centre (x, then y, then z; -0 equals +0), to
// find coincident centres in O(n log n) without a hash of every particle.
template <class S>
std::size_t first_coincident_pair(const Vec3Column<S>& x, std::size_t& other) {
  std::vector<std::size_t> order(x.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  auto less = [&](std::size_t a, std::size_t b) {
    for (int c = 0; c < 3; ++c)
      if (x[a][c] != x[b][c]) return x[a][c] < x[b][c];
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);
  for (std::size_t k = 1; k < order.size(); ++k)
    if (x[order[k - 1]] == x[order[k]]) {
      other = std::max(order[k - 1], order[k]);
      return std::min(order[k - 1], order[k]);
    }
  return x.size();
}

}  // namespace detail

// Writes the packing; throws bdem::Error if a field cannot be written in
// the format (names with spaces, phases out of range, non-finite values).
template <class S>
void write_packing_text(std::ostream& out, const Packing<S>& p) {
  using detail::concat;
  require(p.format_version == packing_text_format_version, "packing format_version",
          p.format_version, concat("this writer writes version ", packing_text_format_version));
  require(detail::valid_token(p.units), "packing units", p.units, "must be one word");
  require(detail::valid_token(p.domain.kind), "packing domain kind", p.domain.kind,
          "must be one word");
  require(!p.phase_names.empty(), "packing phase count", p.phase_names.size(), "must be >= 1");
  for (const auto& n : p.phase_names)
    require(detail::valid_token(n), "packing phase name", n, "must be one word without '#'");
  require(p.position.size() == p.size() && p.phase.size() == p.size(), "packing column sizes",
          p.position.size(), concat("must all equal the radius count ", p.size()));
  std::string text;
  text.reserve(128 + p.size() * 100);
  text += concat("# bdem-packing-text ", p.format_version, "\n");
  text += "# units: " + p.units + "\n";
  text += "# columns: x y z r phase\n";
  text += "# domain: " + p.domain.kind;
  for (const auto& [key, value] : p.domain.parameters) {
    require(detail::valid_token(key), "packing domain parameter name", key, "must be one word");
    require(std::isfinite(double(value)), concat("packing domain ", key), value, "must be finite");
    text += " " + key + " " + format_number(double(value));
  }
  text += "\n# phases:";
  for (const auto& n : p.phase_names) text += " " + n;
  text += concat("\n# seed: ", p.seed, "\n");
  for (const auto& [key, value] : p.settings) {
    require(detail::valid_token(key), "packing setting name", key, "must be one word");
    require(value.find('\n') == std::string::npos, concat("packing setting ", key), value,
            "must be one line");
    text += "# setting: " + key + (value.empty() ? "" : " " + value) + "\n";
  }
  for (const auto& c : p.comments) {
    require(c.find('\n') == std::string::npos, "packing comment", c, "must be one line");
    text += "# comment: " + c + "\n";
  }
  text += concat("# particles: ", p.size(), "\n");
  out << text;
  text.clear();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& x = p.position[k];
    for (int c = 0; c < 3; ++c)
      require(std::isfinite(double(x[c])), concat("packing particle ", k, " position"), x[c],
              "must be finite");
    require(std::isfinite(double(p.radius[k])) && p.radius[k] > S(0),
            concat("packing particle ", k, " radius"), p.radius[k], "must be finite and > 0");
    require(p.phase[k] < p.phase_names.size(), concat("packing particle ", k, " phase"),
            p.phase[k], concat("must be < the phase count (", p.phase_names.size(), ")"));
    text += format_number(double(x[0]));
    text += ' ';
    text += format_number(double(x[1]));
    text += ' ';
    text += format_number(double(x[2]));
    text += ' ';
    text += format_number(double(p.radius[k]));
    text += ' ';
    text += std::to_string(p.phase[k]);
    text += '\n';
    if (text.size() > (1u << 20)) {
      out << text;
      text.clear();
    }
  }
  out << text;
  if (!out) throw Error("packing text: write failed");
}

template <class S>
void write_packing_text(const std::string& path, const Packing<S>& p) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(detail::concat(path, ": cannot open for writing"));
  write_packing_text(out, p);
  out.close();
  if (!out) throw Error(detail::concat(path, ": write failed"));
}

// Reads a packing; `source` names the input in error messages.
template <class S = double>
Packing<S> read_packing_text(std::istream& in, const std::string& source = "<stream>") {
  using detail::concat;
  Packing<S> p;
  std::string line;
  std::size_t number = 0;
  auto fail = [&](const std::string& what) -> void {
    throw Error(concat(source, ":", number, ": ", what));
  };
  const auto quote = detail::quote_field;
  // Line of each header field once seen (0: not yet), to refuse a field given twice.
  std::size_t units_line = 0, columns_line = 0, domain_line = 0, phases_line = 0, seed_line = 0,
              count_line = 0;
  auto once = [&](std::size_t& seen, const char* field) {
    if (seen != 0)
      fail(concat("'# ", field, ":' is given twice (first on line ", seen,
                  "); expected each header field once"));
    seen = number;
  };
  std::size_t declared = 0;
  bool in_body = false;
  std::vector<std::size_t> particle_line;  // line of each particle, for messages
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1 && line.size() >= 3 && std::memcmp(line.data(), "\xEF\xBB\xBF", 3) == 0)
      fail("starts with a UTF-8 byte order mark; expected '# bdem-packing-text <version>' as "
           "the first bytes (save the file without a BOM)");
    if (line.find('\r') != std::string::npos)
      fail("carriage return ('\\r') inside the line; expected Unix or Windows line endings only");
    if (line.find('\0') != std::string::npos)
      fail("NUL byte inside the line; expected a text file");
    if (line.empty()) fail("blank line; expected a '#' header line or 'x y z r phase' (no blank lines)");
    if (line[0] == '#') {
      if (number == 1) {
        const auto t = detail::split_spaces(line);
        if (t.size() != 3 || t[0] != "#" || t[1] != "bdem-packing-text")
          fail(concat("expected '# bdem-packing-text <version>' (the format's first line), found ",
                      quote(line)));
        double v;
        if (!detail::parse_packing_number(t[2], v) || v != std::floor(v))
          fail(concat("format version ", quote(t[2]), " is not an integer"));
        if (v != double(packing_text_format_version))
          fail(concat("format version ", t[2], " is not supported (this reader reads version ",
                      packing_text_format_version, ")"));
        p.format_version = packing_text_format_version;
        continue;
      }
      if (in_body) continue;  // a comment among the particles (YADE skips them too)
      std::string_view rest(line);
      rest.remove_prefix(1);
      if (!rest.empty() && rest[0] == ' ') rest.remove_prefix(1);
      const auto colon = rest.find(':');
      const std::string key(colon == std::string_view::npos ? std::string_view() : rest.substr(0, colon));
      std::string_view value = colon == std::string_view::npos ? rest : rest.substr(colon + 1);
      if (!value.empty() && value[0] == ' ') value.remove_prefix(1);
      const auto tokens = detail::split_spaces(value);
      if (key == "units") {
        once(units_line, "units");
        if (tokens.size() != 1 || tokens[0] != "m")
          fail(concat("units ", quote(value), ": expected 'm' (SI; convert other units before writing)"));
        // p.units is "m" already (assigning the literal trips GCC 12's -Wrestrict false positive)
      } else if (key == "columns") {
        once(columns_line, "columns");
        if (tokens.size() != 5 || tokens[0] != "x" || tokens[1] != "y" || tokens[2] != "z" ||
            tokens[3] != "r" || tokens[4] != "phase")
          fail(concat("columns ", quote(value), ": expected 'x y z r phase'"));
      } else if (key == "domain") {
        once(domain_line, "domain");
        if (tokens.empty() || tokens.size() % 2 != 1)
          fail(concat("domain ", quote(value), ": expected '<kind> <name> <value> ...'"));
        p.domain.kind = std::string(tokens[0]);
        for (std::size_t k = 1; k < tokens.size(); k += 2) {
          double v;
          if (!detail::parse_packing_number(tokens[k + 1], v) || !std::isfinite(v))
            fail(concat("domain parameter ", quote(tokens[k]), " = ", quote(tokens[k + 1]),
                        ": expected a finite number"));
          p.domain.parameters.emplace_back(std::string(tokens[k]), S(v));
        }
        try {
          make_domain(p.domain);
        } catch (const Error& e) {
          fail(e.what());
        }
      } else if (key == "phases") {
        once(phases_line, "phases");
        if (tokens.empty()) fail("phases: expected one or more phase names");
        if (tokens.size() > std::size_t(std::numeric_limits<PhaseId>::max()) + 1)
          fail(concat("phases: ", tokens.size(), " names; expected at most ",
                      std::size_t(std::numeric_limits<PhaseId>::max()) + 1));
        for (const auto& t : tokens) {
          if (!detail::valid_token(t))
            fail(concat("phases: name ", quote(t), ": expected a word without '#'"));
          for (const auto& n : p.phase_names)
            if (n == t) fail(concat("phases: name ", quote(t), " is given twice"));
          p.phase_names.emplace_back(t);
        }
      } else if (key == "seed") {
        once(seed_line, "seed");
        std::uint64_t seed = 0;
        const auto res = tokens.size() == 1
                             ? std::from_chars(tokens[0].data(), tokens[0].data() + tokens[0].size(), seed)
                             : std::from_chars_result{nullptr, std::errc::invalid_argument};
        if (res.ec != std::errc() || res.ptr != tokens[0].data() + tokens[0].size())
          fail(concat("seed ", quote(value), ": expected an unsigned integer below 2^64"));
        p.seed = seed;
      } else if (key == "setting") {
        if (tokens.empty()) fail("setting: expected '<name> <value>'");
        if (!detail::valid_token(tokens[0]))
          fail(concat("setting name ", quote(tokens[0]), ": expected a word without '#'"));
        const std::string name(tokens[0]);
        std::string_view v = value.substr(std::size_t(tokens[0].data() + tokens[0].size() - value.data()));
        if (!v.empty() && v[0] == ' ') v.remove_prefix(1);
        p.settings.emplace_back(name, std::string(v));
      } else if (key == "comment") {
        p.comments.emplace_back(value);
      } else if (key == "particles") {
        once(count_line, "particles");
        std::uint64_t n = 0;
        const auto res = tokens.size() == 1
                             ? std::from_chars(tokens[0].data(), tokens[0].data() + tokens[0].size(), n)
                             : std::from_chars_result{nullptr, std::errc::invalid_argument};
        if (res.ec != std::errc() || res.ptr != tokens[0].data() + tokens[0].size() ||
            n > std::uint64_t(std::numeric_limits<std::size_t>::max() / 2))
          fail(concat("particles ", quote(value), ": expected the particle count"));
        declared = std::size_t(n);
        // The count is the file's word, not a promise: reserve at most what
        // a million lines need (a huge count must not exhaust memory).
        const std::size_t reserve = std::min<std::size_t>(declared, std::size_t(1) << 20);
        p.position.reserve(reserve);
        p.radius.reserve(reserve);
        p.phase.reserve(reserve);
        particle_line.reserve(reserve);
      } else {
        fail(concat("unknown header line ", quote(line),
                    "; expected '# <field>: ...' with field units, columns, domain, phases, seed, "
                    "setting, comment or particles"));
      }
      continue;
    }
    if (number == 1) fail("expected '# bdem-packing-text <version>' (the format's first line)");
    if (!in_body) {
      if (!units_line) fail("particle line before the '# units: m' header line");
      if (!columns_line) fail("particle line before the '# columns: x y z r phase' header line");
      if (!domain_line) fail("particle line before the '# domain: ...' header line");
      if (!phases_line) fail("particle line before the '# phases: ...' header line");
      if (!seed_line) fail("particle line before the '# seed: ...' header line");
      if (!count_line) fail("particle line before the '# particles: N' header line");
      in_body = true;
    }
    if (p.size() == declared)
      fail(concat("particle line ", p.size() + 1, " but '# particles: ", declared, "' on line ",
                  count_line, "; expected ", declared, " particle lines"));
    const auto t = detail::split_spaces(line);
    if (t.size() != 5)
      fail(concat("expected 5 columns 'x y z r phase', found ", t.size(), " in ", quote(line)));
    double v[4];
    if (const std::string wrong = detail::sphere_columns(t, v); !wrong.empty()) fail(wrong);
    if (!std::isfinite(S(v[0])) || !std::isfinite(S(v[1])) || !std::isfinite(S(v[2])) ||
        !std::isfinite(S(v[3])) || !(S(v[3]) > S(0)))
      fail(concat("line ", quote(line), ": a value does not fit the scalar type of the reader"));
    unsigned long ph = 0;
    const auto res = std::from_chars(t[4].data(), t[4].data() + t[4].size(), ph);
    if (res.ec != std::errc() || res.ptr != t[4].data() + t[4].size())
      fail(concat("column 5 (phase) = ", quote(t[4]), ": expected a phase index 0..",
                  p.phase_names.size() - 1));
    if (ph >= p.phase_names.size())
      fail(concat("column 5 (phase) = ", ph, ": expected a phase index 0..",
                  p.phase_names.size() - 1, " (the '# phases:' line lists ", p.phase_names.size(),
                  ")"));
    p.add(Vec3<S>(S(v[0]), S(v[1]), S(v[2])), S(v[3]), PhaseId(ph));
    particle_line.push_back(number);
  }
  if (in.bad()) throw Error(concat(source, ": read failed"));
  if (number == 0) throw Error(concat(source, ": empty; expected a bdem packing text file"));
  ++number;  // messages below point past the last line
  // Without particle lines the checks before the first one did not run
  // (found by fuzz_packing_text: a header without '# domain:' was read).
  if (!units_line) fail("end of file before the '# units: m' header line");
  if (!columns_line) fail("end of file before the '# columns: x y z r phase' header line");
  if (!domain_line) fail("end of file before the '# domain: ...' header line");
  if (!phases_line) fail("end of file before the '# phases: ...' header line");
  if (!seed_line) fail("end of file before the '# seed: ...' header line");
  if (!count_line) fail("end of file before the '# particles: N' header line");
  if (p.size() != declared)
    throw Error(concat(source, ":", count_line, ": '# particles: ", declared, "' but the file has ",
                       p.size(), " particle lines"));
  std::size_t other = 0;
  const std::size_t first = detail::first_coincident_pair(p.position, other);
  if (first < p.size())
    throw Error(concat(source, ":", particle_line[other], ": particle ", other + 1,
                       " has the same centre as particle ", first + 1, " (line ",
                       particle_line[first], "); expected distinct centres"));
  return p;
}

template <class S = double>
Packing<S> read_packing_text(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(detail::concat(path, ": is a directory; expected a packing text file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(detail::concat(path, ": cannot open for reading (no such file?)"));
  return read_packing_text<S>(in, path);
}

}  // namespace bdem
