#pragma once
// VTK XML UnstructuredGrid (.vtu) output for ParaView (MODEL.md 6, damage
// progress in pictures): particles, intact bonds, broken bonds (the crack
// record) and contacts (force chains), plus a .pvd collection that gives
// ParaView the time of every file.
//
// The files are ASCII: readable and simple, and small enough up to ~1e5
// particles. Floating values are written with 9 significant digits (enough
// for pictures and for float round trips). Every file is written to
// path + ".tmp" and renamed, so a reader never sees half a file; a failure
// throws bdem::Error naming the path.
//
// ParaView: particles.vtu -> Glyph (Sphere, Scale Array "radius", Scale
// Factor 2, since the sphere glyph has radius 0.5); bonds.vtu and
// contacts.vtu -> colour by "normal_force" (Tube for width); broken.vtu ->
// Point Gaussian or Glyph coloured by "mode".
#include <bdem/core/bonds.hpp>
#include <bdem/core/contacts.hpp>
#include <bdem/core/error.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/core/vector.hpp>

#include <charconv>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

namespace bdem {

// Pair names of a phase table in pair-index order ("mortar-mortar", ...),
// for the phase_pair_names field written with bonds and broken bonds.
template <class BondParams, class ContactParams>
std::vector<std::string> pair_names(const PhaseTable<BondParams, ContactParams>& table) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < table.pair_count(); ++k) names.push_back(table.pair_name(PairIndex(k)));
  return names;
}

// Intact bonds per particle. Taken once after create_bonds, it is the
// "initial bond count" that particle_damage needs.
template <class S, class State>
std::vector<Index> bond_counts(std::size_t particle_count, const BondStore<S, State>& bonds) {
  std::vector<Index> count(particle_count, 0);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    for (const Index p : {bonds.i[b], bonds.j[b]}) {
      require(p < particle_count, detail::concat("bond ", b, " particle index"), p,
              detail::concat("must be < the particle count ", particle_count));
      ++count[p];
    }
  }
  return count;
}

// Damage per particle: the fraction of its initial bonds that broke (0 for
// a particle that had none). With include_intact_damage the intact bonds'
// own damage (BondStore::damage, in [0, 1]) is added, so that softening
// shows before bonds break: (broken + sum of intact damage) / initial.
template <class S, class State>
std::vector<S> particle_damage(const BondStore<S, State>& bonds,
                               std::span<const Index> initial_counts,
                               bool include_intact_damage = false) {
  const std::size_t n = initial_counts.size();
  const std::vector<Index> now = bond_counts(n, bonds);
  std::vector<S> lost(n, S(0));
  if (include_intact_damage) {
    require(bonds.damage.size() == bonds.size(), "bond damage column size", bonds.damage.size(),
            detail::concat("must equal the bond count ", bonds.size()));
    for (std::size_t b = 0; b < bonds.size(); ++b) {
      lost[bonds.i[b]] += bonds.damage[b];
      lost[bonds.j[b]] += bonds.damage[b];
    }
  }
  std::vector<S> out(n, S(0));
  for (std::size_t p = 0; p < n; ++p) {
    require(now[p] <= initial_counts[p], detail::concat("initial bond count of particle ", p),
            initial_counts[p], detail::concat("is below its ", now[p], " intact bonds"));
    if (initial_counts[p] == 0) continue;
    out[p] = (S(initial_counts[p] - now[p]) + lost[p]) / S(initial_counts[p]);
  }
  return out;
}

namespace detail {

// One output file written to path + ".tmp" and renamed by commit(); the
// temporary is removed if the writer is destroyed before commit().
class AtomicTextFile {
public:
  explicit AtomicTextFile(std::filesystem::path path)
      : path_(std::move(path)), tmp_(path_.string() + ".tmp") {
    file_ = std::fopen(tmp_.c_str(), "wb");
    if (!file_)
      throw Error(concat(path_.string(), ": cannot open ", tmp_.string(),
                         " for writing (does the directory exist?)"));
    buffer_.reserve(1 << 16);
  }
  AtomicTextFile(const AtomicTextFile&) = delete;
  AtomicTextFile& operator=(const AtomicTextFile&) = delete;
  ~AtomicTextFile() {
    if (file_) {
      std::fclose(file_);
      std::error_code ignored;
      std::filesystem::remove(tmp_, ignored);
    }
  }

  const std::filesystem::path& path() const { return path_; }

  void put(std::string_view text) {
    buffer_.append(text);
    if (buffer_.size() >= (1 << 16)) drain();
  }
  void put(char c) { buffer_.push_back(c); }

  // Locale-independent shortest-enough text of a number.
  template <class T>
  void number(T value) {
    char text[64];
    std::to_chars_result r;
    if constexpr (std::floating_point<T>)
      r = std::to_chars(text, text + sizeof text, value, std::chars_format::general, 9);
    else if constexpr (std::is_signed_v<T>)
      r = std::to_chars(text, text + sizeof text, static_cast<long long>(value));
    else
      r = std::to_chars(text, text + sizeof text, static_cast<unsigned long long>(value));
    buffer_.append(text, std::size_t(r.ptr - text));
  }

  void commit() {
    drain();
    const bool failed = std::ferror(file_) != 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    std::error_code ec;
    if (failed || !closed) {
      std::filesystem::remove(tmp_, ec);
      throw Error(concat(path_.string(), ": write failed (disk full?)"));
    }
    std::filesystem::rename(tmp_, path_, ec);
    if (ec) {
      std::error_code ignored;
      std::filesystem::remove(tmp_, ignored);
      throw Error(concat(path_.string(), ": cannot rename ", tmp_.string(), " into place: ",
                         ec.message()));
    }
  }

private:
  void drain() {
    if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
      throw Error(concat(path_.string(), ": write failed (disk full?)"));
    buffer_.clear();
  }

  std::filesystem::path path_, tmp_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
};

inline std::string xml_escape(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

template <class T>
constexpr const char* vtk_type_name() {
  if constexpr (std::is_same_v<T, double>) return "Float64";
  else if constexpr (std::is_same_v<T, float>) return "Float32";
  else if constexpr (std::is_same_v<T, std::uint8_t>) return "UInt8";
  else if constexpr (std::is_same_v<T, std::int32_t>) return "Int32";
  else if constexpr (std::is_same_v<T, std::int64_t>) return "Int64";
  else if constexpr (std::is_same_v<T, std::uint64_t>) return "UInt64";
  else static_assert(sizeof(T) == 0, "no VTK type name for this value type");
}

// Writes a .vtu piece: header, the data arrays added in order, points and
// cells. Arrays are streamed straight to the file.
class VtuWriter {
public:
  VtuWriter(const std::filesystem::path& path, std::size_t points, std::size_t cells)
      : file_(path), points_(points), cells_(cells) {
    file_.put("<?xml version=\"1.0\"?>\n"
              "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
              "  <UnstructuredGrid>\n");
  }

  const std::filesystem::path& path() const { return file_.path(); }

  // A FieldData string array (VTK's ASCII form: character codes, each
  // string ended by 0). Must come before begin_piece().
  void field_strings(std::string_view name, std::span<const std::string> values) {
    file_.put("    <FieldData>\n      <Array type=\"String\" Name=\"");
    file_.put(xml_escape(name));
    file_.put("\" NumberOfTuples=\"");
    file_.number(values.size());
    file_.put("\" format=\"ascii\">\n");
    for (const auto& v : values) {
      file_.put("        ");
      for (const unsigned char c : v) {
        file_.number(unsigned(c));
        file_.put(' ');
      }
      file_.put("0\n");
    }
    file_.put("      </Array>\n    </FieldData>\n");
  }

  void begin_piece() {
    file_.put("    <Piece NumberOfPoints=\"");
    file_.number(points_);
    file_.put("\" NumberOfCells=\"");
    file_.number(cells_);
    file_.put("\">\n");
  }

  // section: "PointData" or "CellData"; attributes e.g. Scalars="radius".
  void begin_data(std::string_view section, std::string_view attributes = {}) {
    file_.put("      <");
    file_.put(section);
    if (!attributes.empty()) {
      file_.put(' ');
      file_.put(attributes);
    }
    file_.put(">\n");
  }
  void end_data(std::string_view section) {
    file_.put("      </");
    file_.put(section);
    file_.put(">\n");
  }

  // A scalar array: value(k) for k < count. Non-finite values are refused:
  // VTK's ASCII reader cannot parse them and would drop the whole array.
  template <class T, class Get>
  void scalars(std::string_view name, std::size_t count, Get value) {
    open_array<T>(name, 1);
    for (std::size_t k = 0; k < count; ++k) {
      const T v = T(value(k));
      if constexpr (std::floating_point<T>) finite(v, name, k);
      file_.put("          ");
      file_.number(v);
      file_.put('\n');
    }
    close_array();
  }

  // A 3-vector array: vec(k) returns a Vec3.
  template <class T, class Get>
  void vectors(std::string_view name, std::size_t count, Get vec) {
    open_array<T>(name, 3);
    for (std::size_t k = 0; k < count; ++k) {
      const auto v = vec(k);
      file_.put("          ");
      for (int c = 0; c < 3; ++c) {
        finite(T(v[c]), name, k);
        file_.number(T(v[c]));
        file_.put(c < 2 ? ' ' : '\n');
      }
    }
    close_array();
  }

  template <class T, class Get>
  void points(Get position) {
    file_.put("      <Points>\n");
    vectors<T>("Points", points_, position);
    file_.put("      </Points>\n");
  }

  // Cells of `nodes` points each (1: VTK_VERTEX, 2: VTK_LINE);
  // node(c, k) is the k-th point of cell c.
  template <class Get>
  void cells(int nodes, Get node) {
    const std::uint8_t type = nodes == 1 ? 1 : 3;
    file_.put("      <Cells>\n");
    open_array<std::int64_t>("connectivity", 1);
    for (std::size_t c = 0; c < cells_; ++c) {
      file_.put("          ");
      for (int k = 0; k < nodes; ++k) {
        file_.number(std::int64_t(node(c, k)));
        file_.put(k + 1 < nodes ? ' ' : '\n');
      }
    }
    close_array();
    scalars<std::int64_t>("offsets", cells_, [&](std::size_t c) { return (c + 1) * nodes; });
    scalars<std::uint8_t>("types", cells_, [&](std::size_t) { return type; });
    file_.put("      </Cells>\n");
  }

  void finish() {
    file_.put("    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    file_.commit();
  }

private:
  template <class T>
  void open_array(std::string_view name, int components) {
    file_.put("        <DataArray type=\"");
    file_.put(vtk_type_name<T>());
    file_.put("\" Name=\"");
    file_.put(xml_escape(name));
    file_.put("\"");
    if (components != 1) {
      file_.put(" NumberOfComponents=\"");
      file_.number(components);
      file_.put("\"");
    }
    file_.put(" format=\"ascii\">\n");
  }
  void close_array() { file_.put("        </DataArray>\n"); }

  template <class T>
  void finite(T v, std::string_view name, std::size_t k) const {
    if constexpr (std::floating_point<T>)
      if (!std::isfinite(v))
        throw Error(concat(path().string(), ": ", name, "[", k, "] = ", v,
                           ": must be finite (VTK's ASCII reader cannot read it)"));
  }

  AtomicTextFile file_;
  std::size_t points_, cells_;
};

inline void require_particle_index(const std::filesystem::path& path, std::string_view what,
                            std::size_t k, Index p, std::size_t n) {
  if (p >= n)
    throw Error(concat(path.string(), ": ", what, " ", k, " particle index = ", p,
                       ": must be < the particle count ", n));
}

inline void require_pair_names(const std::filesystem::path& path, std::string_view what,
                               std::size_t k, PairIndex pair, std::span<const std::string> names) {
  if (!names.empty() && pair >= names.size())
    throw Error(concat(path.string(), ": ", what, " ", k, " phase_pair = ", pair,
                       ": outside the ", names.size(), " pair names given"));
}

template <class Column>
void require_size(const std::filesystem::path& path, std::string_view what, const Column& c,
                  std::size_t n, std::string_view of) {
  if (c.size() != n)
    throw Error(concat(path.string(), ": ", what, " has ", c.size(), " entries, expected ", n,
                       " (one per ", of, ")"));
}

}  // namespace detail

// Particles as points with vertex cells: point data radius, phase,
// velocity (vector), spin (vector), id (index in the store) and damage
// (per particle, e.g. particle_damage(); empty: not written).
template <class S>
void write_particles_vtu(const std::filesystem::path& path, const ParticleStore<S>& particles,
                         std::type_identity_t<std::span<const S>> damage = {}) {
  const std::size_t n = particles.size();
  if (!damage.empty()) detail::require_size(path, "damage", damage, n, "particle");
  detail::require_size(path, "velocity", particles.velocity, n, "particle");
  detail::require_size(path, "spin", particles.spin, n, "particle");
  detail::VtuWriter out(path, n, n);
  out.begin_piece();
  out.begin_data("PointData", "Scalars=\"radius\" Vectors=\"velocity\"");
  out.scalars<S>("radius", n, [&](std::size_t p) { return particles.radius[p]; });
  out.scalars<std::int32_t>("phase", n, [&](std::size_t p) { return particles.phase[p]; });
  out.vectors<S>("velocity", n, [&](std::size_t p) { return particles.velocity[p]; });
  out.vectors<S>("spin", n, [&](std::size_t p) { return particles.spin[p]; });
  out.scalars<std::int64_t>("id", n, [](std::size_t p) { return p; });
  if (!damage.empty()) out.scalars<S>("damage", n, [&](std::size_t p) { return damage[p]; });
  out.end_data("PointData");
  out.points<S>([&](std::size_t p) { return particles.position[p]; });
  out.cells(1, [](std::size_t c, int) { return c; });
  out.finish();
}

// Intact bonds as lines between the particle centres: cell data
// normal_force (sigma_n A, positive in tension), normal_strain, damage,
// phase_pair and, when given (one per bond), crack_state. The points are
// all particle centres, so cell k is bond k of the store.
template <class S, class State>
void write_bonds_vtu(const std::filesystem::path& path, const ParticleStore<S>& particles,
                     const BondStore<S, State>& bonds,
                     std::span<const std::uint8_t> crack_state = {},
                     std::span<const std::string> pair_names = {}) {
  const std::size_t n = particles.size(), m = bonds.size();
  detail::require_size(path, "bond j column", bonds.j, m, "bond");
  detail::require_size(path, "bond normal_force", bonds.normal_force, m, "bond");
  detail::require_size(path, "bond damage", bonds.damage, m, "bond");
  detail::require_size(path, "bond length0", bonds.length0, m, "bond");
  detail::require_size(path, "bond pair", bonds.pair, m, "bond");
  if (!crack_state.empty()) detail::require_size(path, "crack_state", crack_state, m, "bond");
  for (std::size_t b = 0; b < m; ++b) {
    detail::require_particle_index(path, "bond", b, bonds.i[b], n);
    detail::require_particle_index(path, "bond", b, bonds.j[b], n);
    detail::require_pair_names(path, "bond", b, bonds.pair[b], pair_names);
  }
  detail::VtuWriter out(path, n, m);
  if (!pair_names.empty()) out.field_strings("phase_pair_names", pair_names);
  out.begin_piece();
  out.begin_data("CellData", "Scalars=\"normal_force\"");
  out.scalars<S>("normal_force", m, [&](std::size_t b) { return bonds.normal_force[b]; });
  out.scalars<S>("normal_strain", m, [&](std::size_t b) {
    const S d = (particles.position[bonds.j[b]] - particles.position[bonds.i[b]]).norm();
    return (d - bonds.length0[b]) / bonds.length0[b];
  });
  out.scalars<S>("damage", m, [&](std::size_t b) { return bonds.damage[b]; });
  out.scalars<std::int32_t>("phase_pair", m, [&](std::size_t b) { return bonds.pair[b]; });
  if (!crack_state.empty())
    out.scalars<std::uint8_t>("crack_state", m, [&](std::size_t b) { return crack_state[b]; });
  out.end_data("CellData");
  out.points<S>([&](std::size_t p) { return particles.position[p]; });
  out.cells(2, [&](std::size_t b, int k) { return k == 0 ? bonds.i[b] : bonds.j[b]; });
  out.finish();
}

// Broken bonds (the crack record) as points at the breakage position:
// point data mode (1 tension, 2 shear, 3 mixed), phase_pair,
// normal_strain and shear_strain at break, step, time, and the two
// particle indices i, j.
template <class S>
void write_broken_bonds_vtu(const std::filesystem::path& path,
                            const std::vector<BrokenBond<S>>& broken,
                            std::span<const std::string> pair_names = {}) {
  const std::size_t m = broken.size();
  for (std::size_t k = 0; k < m; ++k)
    detail::require_pair_names(path, "broken bond", k, broken[k].pair, pair_names);
  detail::VtuWriter out(path, m, m);
  if (!pair_names.empty()) out.field_strings("phase_pair_names", pair_names);
  out.begin_piece();
  out.begin_data("PointData", "Scalars=\"mode\"");
  out.scalars<std::int32_t>("mode", m, [&](std::size_t k) { return int(broken[k].mode); });
  out.scalars<std::int32_t>("phase_pair", m, [&](std::size_t k) { return broken[k].pair; });
  out.scalars<S>("normal_strain", m, [&](std::size_t k) { return broken[k].normal_strain; });
  out.scalars<S>("shear_strain", m, [&](std::size_t k) { return broken[k].shear_strain; });
  out.scalars<std::uint64_t>("step", m, [&](std::size_t k) { return broken[k].step; });
  out.scalars<S>("time", m, [&](std::size_t k) { return broken[k].time; });
  out.scalars<std::int64_t>("i", m, [&](std::size_t k) { return broken[k].i; });
  out.scalars<std::int64_t>("j", m, [&](std::size_t k) { return broken[k].j; });
  out.end_data("PointData");
  out.points<S>([&](std::size_t k) { return broken[k].position; });
  out.cells(1, [](std::size_t c, int) { return c; });
  out.finish();
}

// Touching contacts (overlapping, not bonded) as lines between the
// particle centres with cell data normal_force: the force chains.
template <class S>
void write_contacts_vtu(const std::filesystem::path& path, const ParticleStore<S>& particles,
                        const ContactStore<S>& contacts) {
  const std::size_t n = particles.size();
  detail::require_size(path, "contact j column", contacts.j, contacts.size(), "contact");
  detail::require_size(path, "contact touching", contacts.touching, contacts.size(), "contact");
  detail::require_size(path, "contact normal_force", contacts.normal_force, contacts.size(),
                       "contact");
  std::vector<std::size_t> touching;
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    if (!contacts.touching[c]) continue;
    detail::require_particle_index(path, "contact", c, contacts.i[c], n);
    detail::require_particle_index(path, "contact", c, contacts.j[c], n);
    touching.push_back(c);
  }
  const std::size_t m = touching.size();
  detail::VtuWriter out(path, n, m);
  out.begin_piece();
  out.begin_data("CellData", "Scalars=\"normal_force\"");
  out.scalars<S>("normal_force", m, [&](std::size_t k) { return contacts.normal_force[touching[k]]; });
  out.end_data("CellData");
  out.points<S>([&](std::size_t p) { return particles.position[p]; });
  out.cells(2, [&](std::size_t k, int e) {
    return e == 0 ? contacts.i[touching[k]] : contacts.j[touching[k]];
  });
  out.finish();
}

// A ParaView collection (.pvd): one dataset per time. Files are named as
// they should appear in the .pvd, i.e. relative to the .pvd's folder.
// write() rewrites the whole (small) file atomically, so it can be called
// after every add() and a crashed run still leaves a readable series.
class PvdSeries {
public:
  explicit PvdSeries(std::filesystem::path path) : path_(std::move(path)) {}

  const std::filesystem::path& path() const { return path_; }
  std::size_t size() const { return entries_.size(); }

  void add(double time, std::string file) {
    if (!std::isfinite(time))
      throw Error(detail::concat(path_.string(), ": time = ", time, ": must be finite"));
    if (!entries_.empty() && !(time > entries_.back().first))
      throw Error(detail::concat(path_.string(), ": time = ", time, " for ", file,
                                 ": must be greater than the previous time ",
                                 entries_.back().first));
    if (file.empty()) throw Error(detail::concat(path_.string(), ": empty file name at time ", time));
    entries_.emplace_back(time, std::move(file));
  }

  void write() const {
    detail::AtomicTextFile out(path_);
    out.put("<?xml version=\"1.0\"?>\n"
            "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
            "  <Collection>\n");
    for (const auto& [time, file] : entries_) {
      char text[64];
      // Full precision: close times must stay distinct and ordered.
      const auto r = std::to_chars(text, text + sizeof text, time, std::chars_format::general, 17);
      out.put("    <DataSet timestep=\"");
      out.put(std::string_view(text, std::size_t(r.ptr - text)));
      out.put("\" group=\"\" part=\"0\" file=\"");
      out.put(detail::xml_escape(file));
      out.put("\"/>\n");
    }
    out.put("  </Collection>\n</VTKFile>\n");
    out.commit();
  }

private:
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace bdem
