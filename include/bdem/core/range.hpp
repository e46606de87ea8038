#pragma once
// A closed or half-open interval of accepted values, with the words for it
// (parameter files, bond_coeff lines, law parameter lists).
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace bdem {

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = true, hi_closed = true;

  bool contains(double v) const {
    return std::isfinite(v) && (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi);
  }
  std::string text() const {
    auto bound = [](double v) {
      if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
      std::ostringstream s;
      s.precision(17);
      s << v;
      return s.str();
    };
    std::string out(1, lo_closed && std::isfinite(lo) ? '[' : '(');
    out += bound(lo);
    out += ", ";
    out += bound(hi);
    out += hi_closed && std::isfinite(hi) ? ']' : ')';
    return out;
  }
};
inline Range positive() { return {0, std::numeric_limits<double>::infinity(), false, false}; }
inline Range non_negative() { return {0, std::numeric_limits<double>::infinity(), true, false}; }
inline Range closed(double lo, double hi) { return {lo, hi, true, true}; }
inline Range half_open(double lo, double hi) { return {lo, hi, true, false}; }  // [lo, hi)

}  // namespace bdem
