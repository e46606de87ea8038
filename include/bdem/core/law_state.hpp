#pragma once
// What the bond store asks of a bond law's State, and what it records of
// a break: the first two hooks of a law (laws/concepts.hpp says what a
// law is). They live here, below the laws, because the store
// (core/bonds.hpp, core/law_state_column.hpp) keeps the states: it turns
// a state round when a bond's ends trade places and keeps a split state in
// two arrays; core includes nothing above it.
#include <concepts>
#include <cstdint>
#include <type_traits>

namespace bdem {

// Why a bond was removed (recorded with the broken bond).
enum class BondFailure : std::uint8_t { none = 0, tension = 1, shear = 2, mixed = 3 };

inline const char* to_string(BondFailure f) {
  switch (f) {
    case BondFailure::none: return "none";
    case BondFailure::tension: return "tension";
    case BondFailure::shear: return "shear";
    case BondFailure::mixed: return "mixed";
  }
  return "unknown";
}

// --- Hook 1: a state with a direction --------------------------------------
// What a state measures from i to j (a net slip, a rotation of j relative
// to i) turns round when the bond's ends trade places (BondStore::renumber
// after a particle reordering). A non-empty State says whether it keeps a
// direction, `static constexpr bool has_direction`, and one that does
// provides `reverse_direction()`; one without has no such hook. Why a
// declaration: the hook's absence cannot be seen from outside (a direction
// may sit in any member), and a state without it went wrong after the
// first reordering, silently.
template <class State>
concept DeclaresDirection = requires {
  { State::has_direction } -> std::same_as<const bool&>;
};

namespace detail {
template <class State>
constexpr bool declared_direction() {
  if constexpr (DeclaresDirection<State>) return State::has_direction;
  else return false;
}
}  // namespace detail

template <class State>
concept DirectionalState = DeclaresDirection<State> && State::has_direction &&
                           requires(State& s) {
                             { s.reverse_direction() } -> std::same_as<void>;
                           };

// Declared where needed, and the hook there exactly when declared.
template <class State>
concept LawStateDirection =
    (std::is_empty_v<State> || DeclaresDirection<State>) &&
    detail::declared_direction<State>() == requires(State& s) { s.reverse_direction(); };

// --- Hook 2: a state in a hot and a cold part ----------------------------------
// A State built from two bases, `Hot` (what the law's vector path reads
// every step) and `Cold` (the rest), is stored in two arrays
// (core/law_state_column.hpp). A state that names either part must be
// exactly the two: a third member would not be stored.
template <class State>
concept SplitLawState =
    requires {
      typename State::Hot;
      typename State::Cold;
    } && std::derived_from<State, typename State::Hot> &&
    std::derived_from<State, typename State::Cold> &&
    std::is_trivially_copyable_v<State> &&
    sizeof(State) == sizeof(typename State::Hot) + sizeof(typename State::Cold);

template <class State>
concept LawStateLayout =
    !(requires { typename State::Hot; } || requires { typename State::Cold; }) ||
    SplitLawState<State>;

}  // namespace bdem
