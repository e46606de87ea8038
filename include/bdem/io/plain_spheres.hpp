#pragma once
// Plain sphere lists as other codes write them: YADE's export.text() and
// what ymport.text() reads, and most DEM pre-processors. One sphere per
// line, no header:
//
//   # any comment (YADE writes '#format x_y_z_r')
//   x y z r
//   x y z r phase          (optional 5th column: an integer phase or material id)
//
// Columns are separated by spaces or tabs; lines starting with '#' (after
// optional blanks) are comments; blank lines are ignored; Windows line
// endings are read. Every line has the same column count (4 or 5).
//
//   auto p = bdem::read_plain_spheres<double>("sample.txt", options);
//
// returns the same bdem::Packing as read_packing_text, so the rest of bdem
// (to_particle_store, bonding, the rig) takes it as it takes a bdem file.
// PlainSpheresOptions says what the plain file does not:
//   * scale: multiplies x y z r (a file in mm: 1e-3); the packing is in m.
//   * phase_names: the packing's phases (default aggregate mortar).
//   * phase without a 5th column: aggregate_radius > 0 puts spheres with
//     r >= aggregate_radius (in m, after scaling) in coarse_phase, the rest
//     in fine_phase; aggregate_radius == 0 puts all in single_phase.
//   * phase with a 5th column: the value minus phase_base indexes
//     phase_names (YADE material ids count from 0: base 0; ids counted from
//     1: base 1); use_fifth_column = false ignores the column.
//   * domain: given (taken as is, coordinates unchanged: they must already
//     be in its frame, packing/domain.hpp), or inferred from the spheres:
//     infer = cylinder (axis z, the compression sample) or prism, in
//     bdem's frame, holding every sphere (x +- r), the spheres shifted into
//     that frame: the prism is the spheres' bounding box; the cylinder's
//     axis passes through the centre of that box's x-y extent (not the
//     smallest enclosing circle: a sample that is not centred comes out a
//     little wider), its diameter reaches the farthest sphere, its height
//     is the box's. A sphere touches a wall of either. The packing's comments
//     state the source file, the scale, that the domain was inferred, and
//     the shift (subtract it to get the file's coordinates back).
// The seed is 0 (unknown), format_version and units as in a bdem file.
//
// Errors are bdem::Error naming the source, the line and the bad value:
// a non-number or non-finite coordinate, a radius <= 0, a line with other
// than 4 or 5 columns or with another count than the first sphere line, a
// phase that is not an integer or out of range, two spheres with the same
// centre, and a file without spheres.
#include <bdem/core/error.hpp>
#include <bdem/io/packing_text.hpp>
#include <bdem/packing/domain.hpp>
#include <bdem/packing/packing.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bdem {

enum class PlainDomain { cylinder, prism };

template <class S = double>
struct PlainSpheresOptions {
  S scale = S(1);  // file units -> m (mm: 1e-3)
  std::vector<std::string> phase_names = {"aggregate", "mortar"};
  // Without a 5th column (or use_fifth_column = false):
  S aggregate_radius = S(0);  // > 0: r >= it -> coarse_phase, else fine_phase
  std::string coarse_phase = "aggregate";
  std::string fine_phase = "mortar";
  std::string single_phase = "mortar";  // aggregate_radius == 0: every sphere
  // With a 5th column:
  bool use_fifth_column = true;
  long phase_base = 0;  // file value - phase_base = index into phase_names
  // The domain: given, or inferred from the spheres (and the spheres shifted into its frame).
  std::optional<DomainSpec<S>> domain;
  PlainDomain infer = PlainDomain::cylinder;
};

// Whether a file starts as a bdem packing file ('# bdem-packing-text', after
// blank lines); otherwise a reader may take it as a plain sphere list. A
// file that cannot be opened counts as one (its reader says why it fails).
inline bool is_packing_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) return true;
  for (std::string line; std::getline(in, line);) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    return line.compare(first, 19, "# bdem-packing-text") == 0;
  }
  return false;
}

// Reads a plain sphere list; `source` names the input in error messages.
template <class S = double>
Packing<S> read_plain_spheres(std::istream& in, const PlainSpheresOptions<S>& options = {},
                              const std::string& source = "<stream>") {
  using detail::concat;
  require(std::isfinite(double(options.scale)) && options.scale > S(0), "plain spheres scale",
          options.scale, "must be finite and > 0");
  require(!options.phase_names.empty(), "plain spheres phase count", options.phase_names.size(),
          "must be >= 1");
  require(options.phase_names.size() <= std::size_t(std::numeric_limits<PhaseId>::max()) + 1,
          "plain spheres phase count", options.phase_names.size(), "too many");
  for (std::size_t a = 0; a < options.phase_names.size(); ++a) {
    require(detail::valid_token(options.phase_names[a]), "plain spheres phase name",
            options.phase_names[a], "must be one word without '#'");
    for (std::size_t b = 0; b < a; ++b)
      require(options.phase_names[a] != options.phase_names[b], "plain spheres phase name",
              options.phase_names[a], "is given twice");
  }
  require(std::isfinite(double(options.aggregate_radius)) && options.aggregate_radius >= S(0),
          "plain spheres aggregate_radius", options.aggregate_radius, "must be finite and >= 0");
  Packing<S> p;
  p.phase_names = options.phase_names;
  auto index_of = [&](const std::string& name, const char* what) {
    for (std::size_t k = 0; k < p.phase_names.size(); ++k)
      if (p.phase_names[k] == name) return PhaseId(k);
    std::string known;
    for (const auto& n : p.phase_names) known += (known.empty() ? "" : ", ") + n;
    throw Error(concat("plain spheres ", what, " = ", name, ": not among the phase names (", known,
                       ")"));
  };
  const bool by_radius = options.aggregate_radius > S(0);
  const PhaseId coarse = by_radius ? index_of(options.coarse_phase, "coarse_phase") : 0;
  const PhaseId fine = by_radius ? index_of(options.fine_phase, "fine_phase") : 0;
  const PhaseId single = by_radius ? 0 : index_of(options.single_phase, "single_phase");

  std::string line;
  std::size_t number = 0, columns = 0, columns_line = 0;
  auto fail = [&](const std::string& what) -> void {
    throw Error(concat(source, ":", number, ": ", what));
  };
  const auto quote = detail::quote_field;
  std::vector<std::size_t> sphere_line;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
      line.erase(0, 3);  // a byte order mark: harmless in a plain list
    if (line.find('\0') != std::string::npos) fail("NUL byte inside the line; expected a text file");
    const auto t = detail::split_spaces(line);
    if (t.empty() || t[0][0] == '#') continue;  // blank or comment
    if (t.size() != 4 && t.size() != 5)
      fail(concat("expected 4 columns 'x y z r' or 5 'x y z r phase', found ", t.size(), " in ",
                  quote(line)));
    if (columns == 0) {
      columns = t.size();
      columns_line = number;
    } else if (t.size() != columns) {
      fail(concat("found ", t.size(), " columns in ", quote(line), "; expected ", columns,
                  " as on line ", columns_line, " (every sphere line has the same columns)"));
    }
    double v[4];
    if (const std::string wrong = detail::sphere_columns(t, v); !wrong.empty()) fail(wrong);
    S s[4];
    for (int c = 0; c < 4; ++c) s[c] = S(v[c] * double(options.scale));
    if (!std::isfinite(s[0]) || !std::isfinite(s[1]) || !std::isfinite(s[2]) ||
        !std::isfinite(s[3]) || !(s[3] > S(0)))
      fail(concat("line ", quote(line), ": a value times the scale ", options.scale,
                  " does not fit the scalar type of the reader"));
    PhaseId ph;
    if (columns == 5 && options.use_fifth_column) {
      long id = 0;
      const auto& f = t[4];
      const char* first = f.data() + (f[0] == '+' ? 1 : 0);
      const auto res = std::from_chars(first, f.data() + f.size(), id);
      const long hi = options.phase_base + long(p.phase_names.size()) - 1;
      if (res.ec != std::errc() || res.ptr != f.data() + f.size())
        fail(concat("column 5 (phase) = ", quote(f), ": expected an integer ", options.phase_base,
                    "..", hi));
      if (id < options.phase_base || id > hi)
        fail(concat("column 5 (phase) = ", id, ": expected ", options.phase_base, "..", hi,
                    " (phase_base ", options.phase_base, ", ", p.phase_names.size(), " phase names)"));
      ph = PhaseId(id - options.phase_base);
    } else {
      ph = by_radius ? (s[3] >= options.aggregate_radius ? coarse : fine) : single;
    }
    p.add(Vec3<S>(s[0], s[1], s[2]), s[3], ph);
    sphere_line.push_back(number);
  }
  if (in.bad()) throw Error(concat(source, ": read failed"));
  if (p.size() == 0)
    throw Error(concat(source, ": no sphere lines (", number,
                       " lines read); expected 'x y z r' per line"));
  std::size_t other = 0;
  const std::size_t first = detail::first_coincident_pair(p.position, other);
  if (first < p.size())
    throw Error(concat(source, ":", sphere_line[other], ": sphere ", other + 1,
                       " has the same centre as sphere ", first + 1, " (line ", sphere_line[first],
                       "); expected distinct centres"));

  p.comments.push_back(concat("plain spheres from ", source, ", scale ",
                              format_number(double(options.scale)), " to m, ", columns,
                              " columns"));
  if (options.domain) {
    make_domain(*options.domain);  // throws for a bad spec
    p.domain = *options.domain;
    p.comments.push_back("domain as given (coordinates unchanged)");
    return p;
  }
  // Inferred: a domain of the kind, in bdem's frame, holding every sphere (see the top).
  Vec3<S> lo = Vec3<S>::Constant(std::numeric_limits<S>::max());
  Vec3<S> hi = Vec3<S>::Constant(std::numeric_limits<S>::lowest());
  for (std::size_t k = 0; k < p.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], p.position[k][c] - p.radius[k]);
      hi[c] = std::max(hi[c], p.position[k][c] + p.radius[k]);
    }
  Vec3<S> shift;
  if (options.infer == PlainDomain::prism) {
    shift = -lo;
    p.domain = DomainSpec<S>::prism(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  } else {
    shift = Vec3<S>(-(lo[0] + hi[0]) / 2, -(lo[1] + hi[1]) / 2, -lo[2]);
    S reach = S(0);
    for (std::size_t k = 0; k < p.size(); ++k) {
      const S dx = p.position[k][0] + shift[0], dy = p.position[k][1] + shift[1];
      reach = std::max(reach, std::sqrt(dx * dx + dy * dy) + p.radius[k]);
    }
    p.domain = DomainSpec<S>::cylinder(2 * reach, hi[2] - lo[2]);
  }
  for (auto& x : p.position) x += shift;
  p.comments.push_back(concat("domain inferred from the spheres (", p.domain.kind,
                              "); spheres shifted by ", format_number(double(shift[0])), " ",
                              format_number(double(shift[1])), " ",
                              format_number(double(shift[2])), " m"));
  return p;
}

template <class S = double>
Packing<S> read_plain_spheres(const std::string& path, const PlainSpheresOptions<S>& options = {}) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw Error(detail::concat(path, ": is a directory; expected a plain sphere list"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(detail::concat(path, ": cannot open for reading (no such file?)"));
  return read_plain_spheres<S>(in, options, path);
}

}  // namespace bdem
