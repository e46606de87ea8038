#pragma once
// PhaseTable (MODEL.md 2.1): N particle phases; every unordered pair of
// phases maps to bond parameters or "no bond", and to contact parameters.
// The aggregate/mortar/ITZ table of the concrete model is one instance.
// Entries are per pair, never collapsed to per particle, so an interface
// (ITZ) can be weaker than both phases it joins.
#include <bdem/core/error.hpp>
#include <bdem/core/vector.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace bdem {

// Index of an unordered phase pair in a symmetric N x N table.
using PairIndex = std::uint16_t;

template <class BondParams, class ContactParams>
class PhaseTable {
public:
  using Bond = BondParams;
  using Contact = ContactParams;

  explicit PhaseTable(std::vector<std::string> names) : names_(std::move(names)) {
    require(!names_.empty(), "PhaseTable phase count", names_.size(), "must be >= 1");
    for (std::size_t a = 0; a < names_.size(); ++a)
      for (std::size_t b = 0; b < a; ++b)
        require(names_[a] != names_[b], "PhaseTable phase name", names_[a], "is given twice");
    const auto pairs = names_.size() * (names_.size() + 1) / 2;
    bond_set_.assign(pairs, false);
    bond_.assign(pairs, std::nullopt);
    contact_.assign(pairs, std::nullopt);
    pair_name_.resize(pairs);
    for (std::size_t a = 0; a < names_.size(); ++a)
      for (std::size_t b = a; b < names_.size(); ++b)
        pair_name_[pair(PhaseId(a), PhaseId(b))] = names_[a] + "-" + names_[b];
  }

  std::size_t phase_count() const { return names_.size(); }
  std::size_t pair_count() const { return bond_.size(); }
  const std::string& name(PhaseId p) const { return names_.at(check(p)); }
  const std::string& pair_name(PairIndex k) const { return pair_name_.at(k); }

  PhaseId phase(const std::string& name) const {
    for (std::size_t a = 0; a < names_.size(); ++a)
      if (names_[a] == name) return PhaseId(a);
    std::string known;
    for (const auto& n : names_) known += (known.empty() ? "" : ", ") + n;
    throw Error(detail::concat("phase name = ", name, ": unknown; the table has ", known));
  }

  // Symmetric triangular index of the unordered pair {a, b}.
  PairIndex pair(PhaseId a, PhaseId b) const {
    check(a);
    check(b);
    if (a > b) std::swap(a, b);
    const std::size_t n = names_.size();
    return PairIndex(a * n - a * (a - 1) / 2 + (b - a));
  }

  // Phase pair {a, b} is bonded with these parameters (validated here).
  void set_bond(PhaseId a, PhaseId b, const BondParams& params) {
    params.validate(detail::concat("bond ", pair_name(pair(a, b))));
    bond_[pair(a, b)] = params;
    bond_set_[pair(a, b)] = true;
  }
  // Phase pair {a, b} is never bonded (e.g. aggregate-aggregate).
  void set_no_bond(PhaseId a, PhaseId b) {
    bond_[pair(a, b)] = std::nullopt;
    bond_set_[pair(a, b)] = true;
  }
  void set_contact(PhaseId a, PhaseId b, const ContactParams& params) {
    params.validate(detail::concat("contact ", pair_name(pair(a, b))));
    contact_[pair(a, b)] = params;
  }
  // The same contact parameters for every pair (per-pair overrides may follow).
  void set_contact_all(const ContactParams& params) {
    for (std::size_t a = 0; a < names_.size(); ++a)
      for (std::size_t b = a; b < names_.size(); ++b) set_contact(PhaseId(a), PhaseId(b), params);
  }

  bool bonded(PairIndex k) const { return bond_.at(k).has_value(); }
  const BondParams& bond(PairIndex k) const {
    if (!bond_.at(k)) throw Error(detail::concat("bond ", pair_name(k), ": the pair is not bonded"));
    return *bond_[k];
  }
  const ContactParams& contact(PairIndex k) const {
    if (!contact_.at(k))
      throw Error(detail::concat("contact ", pair_name(k), ": missing table entry"));
    return *contact_[k];
  }

  // Every pair must have said "bond" or "no bond" and have contact
  // parameters; a missing entry is an error, not a default.
  void validate() const {
    for (std::size_t k = 0; k < bond_.size(); ++k) {
      if (!bond_set_[k])
        throw Error(detail::concat("bond ", pair_name_[k],
                                   ": missing table entry (set_bond or set_no_bond)"));
      if (!contact_[k])
        throw Error(detail::concat("contact ", pair_name_[k], ": missing table entry (set_contact)"));
    }
  }

  // Dense copies for hot loops: parameter of pair k at index k (bond
  // entries of unbonded pairs are default-constructed and never used).
  std::vector<BondParams> bond_columns() const {
    std::vector<BondParams> out(bond_.size());
    for (std::size_t k = 0; k < bond_.size(); ++k)
      if (bond_[k]) out[k] = *bond_[k];
    return out;
  }
  std::vector<ContactParams> contact_columns() const {
    validate();
    std::vector<ContactParams> out;
    for (const auto& c : contact_) out.push_back(*c);
    return out;
  }

  PhaseId check(PhaseId p) const {
    require(p < names_.size(), "phase id", p,
            detail::concat("outside the phase table (", names_.size(), " phases)"));
    return p;
  }

private:
  std::vector<std::string> names_;
  std::vector<std::string> pair_name_;
  std::vector<bool> bond_set_;
  std::vector<std::optional<BondParams>> bond_;
  std::vector<std::optional<ContactParams>> contact_;
};

}  // namespace bdem
