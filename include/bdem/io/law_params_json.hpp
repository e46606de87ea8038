#pragma once
// A bond law's parameters in a JSON parameter file, by the law's own list
// of names (laws/param_fields.hpp): read with every key checked against
// its range (io/json_config.hpp), and written so that reading gives the
// same parameters back.
#include <bdem/io/json_config.hpp>
#include <bdem/laws/param_fields.hpp>

#include <climits>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

namespace bdem {

template <NamedParams Law>
typename Law::Params read_law_params(config::Section s, typename Law::Params p) {
  ParamFields<Law>::visit(p, [&](const char* name, auto& m, const auto& allowed) {
    using T = std::remove_reference_t<decltype(m)>;
    if constexpr (std::is_same_v<T, bool>) {
      m = s.boolean(name, m);
    } else if constexpr (std::is_enum_v<T>) {
      const std::vector<std::string> words(allowed.begin(), allowed.end());
      const std::string w = s.choice(name, allowed[std::size_t(m)], words);
      for (std::size_t k = 0; k < words.size(); ++k)
        if (words[k] == w) m = T(k);
    } else if constexpr (std::is_integral_v<T>) {
      const long lo = std::isfinite(allowed.lo) ? long(allowed.lo) : LONG_MIN;
      const long hi = std::isfinite(allowed.hi) ? long(allowed.hi) : LONG_MAX;
      m = T(s.integer(name, long(m), lo, hi));
    } else {
      m = T(s.number(name, double(m), allowed));
    }
  });
  return p;
}

template <NamedParams Law>
config::Json law_params_json(const typename Law::Params& p) {
  config::Json j = config::Json::object();
  ParamFields<Law>::visit(p, [&](const char* name, const auto& m, const auto& allowed) {
    using T = std::remove_cvref_t<decltype(m)>;
    if constexpr (std::is_enum_v<T>)
      j[name] = allowed[std::size_t(m)];
    else
      j[name] = m;
  });
  return j;
}

}  // namespace bdem
