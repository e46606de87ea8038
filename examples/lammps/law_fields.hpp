#pragma once
// The parameters of bdem's bond laws by name, for `bond_coeff TYPE name
// value ...` in LAMMPS (and for writing those lines from a bdem model).
// Names are the Params members of the law headers, as in bdem's parameter
// files; a name not given keeps the law's default.
#include <bdem/laws/cpm_bond.hpp>
#include <bdem/laws/cyclic_damage_bond.hpp>

#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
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
template <class Params>
Field<Params> number(const char* name, double Params::*m) {
  return {name, [m](Params& p, const std::string& v) { p.*m = std::stod(v); },
          [m](const Params& p) { return number_word(p.*m); }};
}
template <class Params>
Field<Params> flag(const char* name, bool Params::*m) {
  return {name,
          [m, name](Params& p, const std::string& v) {
            if (v != "yes" && v != "no" && v != "1" && v != "0")
              throw std::invalid_argument(std::string(name) + " must be yes or no, not " + v);
            p.*m = v == "yes" || v == "1";
          },
          [m](const Params& p) { return std::string(p.*m ? "yes" : "no"); }};
}
}  // namespace detail

template <class Law>
std::vector<Field<typename Law::Params>> law_fields();

template <>
inline std::vector<Field<CyclicDamageBond<double>::Params>> law_fields<CyclicDamageBond<double>>() {
  using P = CyclicDamageBond<double>::Params;
  using detail::flag;
  using detail::number;
  std::vector<Field<P>> f{
      number("E_b", &P::E_b), number("alpha", &P::alpha), number("sigma_t", &P::sigma_t),
      number("tension_softening", &P::tension_softening), number("sigma_c", &P::sigma_c),
      number("compression_softening", &P::compression_softening), number("rho_c", &P::rho_c),
      number("cohesion", &P::cohesion), number("mu_b", &P::mu_b),
      number("shear_softening", &P::shear_softening), number("mu_r", &P::mu_r), number("w_c", &P::w_c),
      number("compression_elastic_limit", &P::compression_elastic_limit),
      number("compression_plastic_fraction", &P::compression_plastic_fraction),
      number("tension_residual_opening", &P::tension_residual_opening),
      number("residual_compaction", &P::residual_compaction), flag("crack_faces", &P::crack_faces),
      flag("cohesion_from_strength", &P::cohesion_from_strength),
      number("break_tolerance", &P::break_tolerance)};
  f.push_back({"softening",
               [](P& p, const std::string& v) {
                 if (v != "linear" && v != "exponential")
                   throw std::invalid_argument("softening must be linear or exponential, not " + v);
                 p.softening = v == "linear" ? SofteningShape::linear : SofteningShape::exponential;
               },
               [](const P& p) { return std::string(to_string(p.softening)); }});
  return f;
}

template <>
inline std::vector<Field<CpmBond<double>::Params>> law_fields<CpmBond<double>>() {
  using P = CpmBond<double>::Params;
  using detail::flag;
  using detail::number;
  return {number("young", &P::young), number("poisson", &P::poisson), number("sigmaT", &P::sigmaT),
          number("tanFrictionAngle", &P::tanFrictionAngle), number("epsCrackOnset", &P::epsCrackOnset),
          number("relDuctility", &P::relDuctility),
          {"damLaw", [](P& p, const std::string& v) { p.damLaw = std::stoi(v); },
           [](const P& p) { return std::to_string(p.damLaw); }},
          number("omegaThreshold", &P::omegaThreshold),
          number("epsSoft", &P::epsSoft), number("relKnSoft", &P::relKnSoft),
          number("equivStrainShearContrib", &P::equivStrainShearContrib),
          flag("neverDamage", &P::neverDamage)};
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
