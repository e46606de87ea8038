#pragma once
// bdem::Error: every invalid input throws it, with a message that names the
// field (or file and line) and the offending value. Nothing is silently
// clamped. Hot loops never throw.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace bdem {

class Error : public std::runtime_error {
public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

namespace detail {
template <class... Parts>
std::string concat(const Parts&... parts) {
  std::ostringstream out;
  out.precision(17);
  (out << ... << parts);
  return out.str();
}
}  // namespace detail

// Throws bdem::Error("<field> = <value>: <expectation>") unless ok.
template <class T>
void require(bool ok, std::string_view field, const T& value, std::string_view expectation) {
  if (!ok) throw Error(detail::concat(field, " = ", value, ": ", expectation));
}

template <class S>
void require_positive(S value, std::string_view field) {
  require(std::isfinite(value) && value > S(0), field, value, "must be finite and > 0");
}

template <class S>
void require_non_negative(S value, std::string_view field) {
  require(std::isfinite(value) && value >= S(0), field, value, "must be finite and >= 0");
}

template <class S>
void require_in_range(S value, S lo, S hi, std::string_view field) {
  require(std::isfinite(value) && value >= lo && value <= hi, field, value,
          detail::concat("must lie in [", lo, ", ", hi, "]"));
}

template <class S>
void require_finite(S value, std::string_view field) {
  require(std::isfinite(value), field, value, "must be finite");
}

}  // namespace bdem
