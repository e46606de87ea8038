#pragma once
// Minimal checks for plain CTest executables: a failed CHECK prints where
// and why, and the test returns non-zero from report().
#include <bdem/core/error.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace check {
inline int failures = 0;

inline void fail(const char* file, int line, const std::string& what) {
  ++failures;
  std::fprintf(stderr, "%s:%d: FAILED: %s\n", file, line, what.c_str());
}

inline int report(const char* name) {
  if (failures == 0) std::printf("%s: all checks passed\n", name);
  else std::fprintf(stderr, "%s: %d check(s) failed\n", name, failures);
  return failures == 0 ? 0 : 1;
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}
}  // namespace check

#define CHECK(cond) \
  do { if (!(cond)) check::fail(__FILE__, __LINE__, #cond); } while (0)

#define CHECK_NEAR(a, b, tol)                                                                 \
  do {                                                                                        \
    const double va_ = (a), vb_ = (b), vt_ = (tol);                                           \
    if (!(std::abs(va_ - vb_) <= vt_))                                                        \
      check::fail(__FILE__, __LINE__,                                                         \
                  bdem::detail::concat(#a " = ", va_, " vs " #b " = ", vb_, " (tol ", vt_, ")")); \
  } while (0)

#define CHECK_REL(a, b, rel)                                                                   \
  do {                                                                                         \
    const double va_ = (a), vb_ = (b), vr_ = (rel);                                            \
    if (!(std::abs(va_ - vb_) <= vr_ * std::abs(vb_)))                                         \
      check::fail(__FILE__, __LINE__,                                                          \
                  bdem::detail::concat(#a " = ", va_, " vs " #b " = ", vb_, " (rel ", vr_, ")")); \
  } while (0)

// The statement must throw bdem::Error whose message contains every part.
#define CHECK_THROWS_WITH(stmt, ...)                                                        \
  do {                                                                                      \
    bool thrown_ = false;                                                                   \
    try { stmt; } catch (const bdem::Error& e_) {                                           \
      thrown_ = true;                                                                       \
      for (const std::string part_ : {__VA_ARGS__})                                         \
        if (!check::contains(e_.what(), part_))                                             \
          check::fail(__FILE__, __LINE__,                                                   \
                      std::string("message '") + e_.what() + "' lacks '" + part_ + "'");    \
      std::printf("  ok, refused: %s\n", e_.what());                                        \
    }                                                                                       \
    if (!thrown_) check::fail(__FILE__, __LINE__, "no bdem::Error from: " #stmt);          \
  } while (0)
