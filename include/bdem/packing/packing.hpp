#pragma once
// A packing as data (MODEL.md 5): the header fields of the packing text
// format (io/packing_text.hpp) and the particle columns x y z r phase.
// The generator (packing/generator.hpp) produces it, the reader fills it,
// and to_particle_store() turns it into the simulation's particles,
// mapping its phase names onto a PhaseTable.
#include <bdem/core/error.hpp>
#include <bdem/core/particles.hpp>
#include <bdem/core/phase_table.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/packing/domain.hpp>

#include <charconv>
#include <sstream>
#include <cstdint>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace bdem {

inline constexpr int packing_text_format_version = 1;

template <class S = double>
struct Packing {
  int format_version = packing_text_format_version;
  std::string units = "m";
  DomainSpec<S> domain;
  std::vector<std::string> phase_names;  // phase column value k names phase_names[k]
  std::uint64_t seed = 0;
  // Generator settings, in order: key (no spaces) and value text.
  std::vector<std::pair<std::string, std::string>> settings;
  // Other header lines, kept verbatim (without the leading "# ").
  std::vector<std::string> comments;

  Vec3Column<S> position;
  std::vector<S> radius;
  std::vector<PhaseId> phase;

  std::size_t size() const { return radius.size(); }

  void add(const Vec3<S>& x, S r, PhaseId p) {
    position.push_back(x);
    radius.push_back(r);
    phase.push_back(p);
  }

  // Index of a phase name; throws bdem::Error listing the known names.
  PhaseId phase_id(std::string_view name) const {
    for (std::size_t k = 0; k < phase_names.size(); ++k)
      if (phase_names[k] == name) return PhaseId(k);
    std::string known;
    for (const auto& n : phase_names) known += (known.empty() ? "" : ", ") + n;
    throw Error(detail::concat("phase name = ", name, ": unknown; the packing has ", known));
  }
  bool has_phase(std::string_view name) const {
    for (const auto& n : phase_names)
      if (n == name) return true;
    return false;
  }

  const std::string* setting(std::string_view key) const {
    for (const auto& [k, v] : settings)
      if (k == key) return &v;
    return nullptr;
  }

  friend bool operator==(const Packing&, const Packing&) = default;
};

// Numbers in text: shortest form that keeps 17 significant digits (the
// '%.17g' of C, without its dependence on the C locale), so a double
// survives a write and a read bit for bit.
inline std::string format_number(double v) {
  char buffer[64];
  const auto res = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general, 17);
  return std::string(buffer, res.ptr);
}

// Shortest text that reads back as the same double (for messages).
inline std::string short_number(double v) {
  char buffer[64];
  const auto res = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, res.ptr);
}

// Parses the whole of `text` as a number; false if it is not one.
inline bool parse_number(std::string_view text, double& out) {
  if (text.empty()) return false;
  const char* first = text.data();
  if (*first == '+') ++first;  // from_chars does not take a leading '+'
  const auto res = std::from_chars(first, text.data() + text.size(), out);
  return res.ec == std::errc() && res.ptr == text.data() + text.size();
}

namespace detail {

inline std::string join_numbers(const std::vector<double>& v) {
  std::string out;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k) out += ' ';
    out += format_number(v[k]);
  }
  return out;
}

inline std::vector<double> split_numbers(const std::string& text, const std::string& key) {
  std::vector<double> out;
  std::istringstream in(text);
  std::string token;
  while (in >> token) {
    double v;
    if (!parse_number(token, v))
      throw Error(concat("packing setting ", key, ": '", token, "' is not a number"));
    out.push_back(v);
  }
  return out;
}

}  // namespace detail

// Phase-table entry for tables that only say which pairs are bonded (for
// packing statistics and for tools that bond a packing without a law).
struct BondTopology {
  void validate(std::string_view) const {}
};

// The bonding topology of MODEL.md 2.1 over any list of phases: a pair is
// bonded iff at least one of its phases is `bonding_phase` (mortar), so
// aggregate-aggregate is never bonded, mortar-mortar (MM) and
// aggregate-mortar (ITZ) are.
inline PhaseTable<BondTopology, BondTopology> bonding_topology(
    const std::vector<std::string>& phase_names, const std::string& bonding_phase = "mortar") {
  PhaseTable<BondTopology, BondTopology> table(phase_names);
  const PhaseId m = table.phase(bonding_phase);
  for (std::size_t a = 0; a < phase_names.size(); ++a)
    for (std::size_t b = a; b < phase_names.size(); ++b) {
      if (a == m || b == m)
        table.set_bond(PhaseId(a), PhaseId(b), BondTopology{});
      else
        table.set_no_bond(PhaseId(a), PhaseId(b));
    }
  table.set_contact_all(BondTopology{});
  return table;
}

// Particles of a packing with phase ids of `table` (matched by name: an
// unknown name throws bdem::Error) and the given density per packing phase
// (one value: the same for all).
template <class S, class B, class C>
ParticleStore<S> to_particle_store(const Packing<S>& packing, const PhaseTable<B, C>& table,
                                   const std::vector<S>& density) {
  require(density.size() == 1 || density.size() == packing.phase_names.size(), "density count",
          density.size(),
          detail::concat("must be 1 or the packing's phase count (", packing.phase_names.size(), ")"));
  std::vector<PhaseId> map;
  for (const auto& name : packing.phase_names) map.push_back(table.phase(name));
  ParticleStore<S> particles;
  particles.reserve(packing.size());
  for (std::size_t p = 0; p < packing.size(); ++p) {
    require(packing.phase[p] < map.size(), detail::concat("particle ", p, " phase"),
            packing.phase[p], detail::concat("must be < the phase count (", map.size(), ")"));
    const S rho = density.size() == 1 ? density[0] : density[packing.phase[p]];
    particles.add(packing.position[p], packing.radius[p], rho, map[packing.phase[p]]);
  }
  return particles;
}

}  // namespace bdem
