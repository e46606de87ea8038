// The parameter lists of the bond laws (laws/param_fields.hpp) and what
// is made from them: JSON parameter files (io/law_params_json.hpp) and
// LAMMPS' bond_coeff words (examples/lammps/law_fields.hpp, header-only,
// no LAMMPS needed). Each writer's words read back to the same bits, every
// field is named once, and a value outside its range is refused by both.
#if __has_include(<nlohmann/json.hpp>)
#include "check.hpp"

#include <bdem/io/law_params_json.hpp>
#include <bdem/laws/param_fields.hpp>

#include "../examples/lammps/law_fields.hpp"

#include <cstdio>
#include <cstring>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace {

// Every field of p changed from its default (a number scaled within its
// range, a flag flipped, an enumeration moved on), so that a field a
// reader drops shows up as a default.
template <class Law>
typename Law::Params changed(typename Law::Params p) {
  bdem::ParamFields<Law>::visit(p, [](const char*, auto& m, const auto& allowed) {
    using T = std::remove_reference_t<decltype(m)>;
    if constexpr (std::is_same_v<T, bool>) m = !m;
    else if constexpr (std::is_enum_v<T>) m = T((std::size_t(m) + 1) % allowed.size());
    else if constexpr (std::is_integral_v<T>) m = allowed.contains(double(m) + 1) ? m + 1 : m - 1;
    else {
      const double x = m == 0 ? 0.3 : double(m) * 0.731;
      m = T(allowed.contains(x) ? x : 0.5 * (allowed.lo + allowed.hi));
    }
  });
  return p;
}

// Field-by-field bit equality of two Params, and how many fields differ.
template <class Law>
int differing(const typename Law::Params& a, const typename Law::Params& b) {
  std::vector<std::vector<unsigned char>> bytes;
  auto collect = [&](const typename Law::Params& p) {
    bytes.clear();
    bdem::ParamFields<Law>::visit(p, [&](const char*, const auto& m, const auto&) {
      std::vector<unsigned char> v(sizeof m);
      std::memcpy(v.data(), &m, sizeof m);
      bytes.push_back(v);
    });
    return bytes;
  };
  const auto x = collect(a), y = collect(b);
  int n = 0;
  for (std::size_t k = 0; k < x.size(); ++k) n += x[k] != y[k];
  return n;
}

template <class Law>
void round_trips(const char* law, const std::string& out_of_range_name, const std::string& out_of_range_value) {
  using P = typename Law::Params;
  const P d{}, c = changed<Law>(d);
  std::set<std::string> names;
  int fields = 0;
  bdem::ParamFields<Law>::visit(c, [&](const char* name, const auto&, const auto&) {
    names.insert(name);
    ++fields;
  });
  std::printf("%s: %d fields, %d changed from the defaults\n", law, fields, differing<Law>(d, c));
  CHECK(int(names.size()) == fields);       // each name once
  CHECK(differing<Law>(d, c) == fields);    // the probe changed every field

  // JSON: written, read over the defaults, the same bits.
  const auto j = bdem::law_params_json<Law>(c);
  CHECK(int(j.size()) == fields);
  const P back = bdem::read_law_params<Law>(bdem::config::Section(j, "probe.json", "bond"), d);
  CHECK(differing<Law>(c, back) == 0);

  // bond_coeff words: written, set over the defaults, the same bits.
  const std::string words = bdem::lammps::field_words<Law>(c);
  std::vector<std::string> list;
  for (std::size_t a = 0, b; a < words.size(); a = b + 1) {
    b = words.find(' ', a);
    if (b == std::string::npos) b = words.size();
    list.push_back(words.substr(a, b - a));
  }
  CHECK(int(list.size()) == 2 * fields);
  P set = d;
  bdem::lammps::set_fields<Law>(set, list);
  CHECK(differing<Law>(c, set) == 0);

  // Out of range: refused by both, naming the field.
  auto bad = j;
  bad[out_of_range_name] = bdem::config::Json::parse(out_of_range_value);
  CHECK_THROWS_WITH(bdem::read_law_params<Law>(bdem::config::Section(bad, "probe.json", "bond"), d),
                    out_of_range_name);
  // (LAMMPS' bond style turns std::invalid_argument into its error).
  auto refused = [&](const std::vector<std::string>& w, const std::string& part) {
    P q = d;
    try {
      bdem::lammps::set_fields<Law>(q, w);
    } catch (const std::invalid_argument& e) {
      std::printf("  ok, refused: %s\n", e.what());
      return check::contains(e.what(), part);
    }
    return false;
  };
  CHECK(refused({out_of_range_name, out_of_range_value}, out_of_range_name + " = " + out_of_range_value + " is outside"));
  CHECK(refused({"no_such_field", "1"}, "unknown parameter no_such_field"));
}

}  // namespace

int main() {
  round_trips<bdem::CyclicDamageBond<double>>("CyclicDamageBond", "rho_c", "1.5");
  round_trips<bdem::CpmBond<double>>("CpmBond", "damLaw", "2");
  return check::report("test_param_fields");
}
#else
#include <cstdio>
int main() {
  std::puts("test_param_fields: nlohmann_json not found, skipped");
  return 77;
}
#endif
