#pragma once
// The parameters of bdem's bond laws by name, for `bond_coeff TYPE name
// value ...` in LAMMPS (and for writing those lines from a bdem model).
// Names are the Params members of the law headers, as in bdem's parameter
// files; a name not given keeps the law's default.
#include <bdem/laws/param_fields.hpp>

#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace bdem::lammps {

template <class Params>
struct Field {
  std::string name;
  std::function<void(Params&, const std::string&)> set;
  std::function<std::string(const Params&)> get;
};

// A number as LAMMPS reads it back bit for bit.
inline std::string number_word(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

namespace detail {
// One field's value from its word: a number checked against its range, a
// flag yes/no (or 1/0), an enumeration by its name.
template <class T, class Allowed>
void assign(T& m, const std::string& key, const std::string& v, const Allowed& allowed) {
  if constexpr (std::is_same_v<T, bool>) {
    if (v != "yes" && v != "no" && v != "1" && v != "0")
      throw std::invalid_argument(key + " must be yes or no, not " + v);
    m = v == "yes" || v == "1";
  } else if constexpr (std::is_enum_v<T>) {
    std::string list;
    for (std::size_t k = 0; k < allowed.size(); ++k) {
      if (v == allowed[k]) {
        m = T(k);
        return;
      }
      list += std::string(k ? " or " : "") + allowed[k];
    }
    throw std::invalid_argument(key + " must be " + list + ", not " + v);
  } else {
    const double x = std::is_integral_v<T> ? double(std::stol(v)) : std::stod(v);
    if (!allowed.contains(x)) throw std::invalid_argument(key + " = " + v + " is outside " + allowed.text());
    m = T(x);
  }
}

template <class T, class Allowed>
std::string word(const T& m, const Allowed& allowed) {
  if constexpr (std::is_same_v<T, bool>) return m ? "yes" : "no";
  else if constexpr (std::is_enum_v<T>) return allowed[std::size_t(m)];
  else if constexpr (std::is_integral_v<T>) return std::to_string(m);
  else return number_word(double(m));
}
}  // namespace detail

// The law's fields (laws/param_fields.hpp), in its order.
template <NamedParams Law>
std::vector<Field<typename Law::Params>> law_fields() {
  using P = typename Law::Params;
  std::vector<Field<P>> out;
  P probe{};
  ParamFields<Law>::visit(probe, [&](const char* name, auto&, const auto&) {
    const std::string key(name);
    out.push_back({key,
                   [key](P& p, const std::string& v) {
                     ParamFields<Law>::visit(p, [&](const char* n, auto& m, const auto& allowed) {
                       if (key == n) detail::assign(m, key, v, allowed);
                     });
                   },
                   [key](const P& p) {
                     std::string w;
                     ParamFields<Law>::visit(p, [&](const char* n, const auto& m, const auto& allowed) {
                       if (key == n) w = detail::word(m, allowed);
                     });
                     return w;
                   }});
  });
  return out;
}

// `name value name value ...` onto p; throws on an unknown name.
template <class Law>
void set_fields(typename Law::Params& p, const std::vector<std::string>& words) {
  if (words.size() % 2) throw std::invalid_argument("expected name value pairs");
  const auto fields = law_fields<Law>();
  for (std::size_t k = 0; k < words.size(); k += 2) {
    bool found = false;
    for (const auto& f : fields)
      if (f.name == words[k]) {
        f.set(p, words[k + 1]);
        found = true;
      }
    if (!found) {
      std::string known;
      for (const auto& f : fields) known += " " + f.name;
      throw std::invalid_argument("unknown parameter " + words[k] + " (known:" + known + ")");
    }
  }
}

// The `name value ...` words of p (every field).
template <class Law>
std::string field_words(const typename Law::Params& p) {
  std::string out;
  for (const auto& f : law_fields<Law>()) out += (out.empty() ? "" : " ") + f.name + " " + f.get(p);
  return out;
}

}  // namespace bdem::lammps
