#pragma once
// The parameters of a bond law by name: one list per law, from which the
// parameter-file reader and writer (concrete/config_json.hpp) and LAMMPS'
// bond_coeff lines (examples/lammps/law_fields.hpp) are made, so a new
// parameter is added once.
//
// ParamFields<Law>::visit(params, f) calls, in a fixed order,
//   f(name, member, Range)        for a number (the accepted values),
//   f(name, member, Range{})      for a flag (bool) or an integer,
//   f(name, member, names)        for an enumeration (names[k]: the word of
//                                 the enumerator k, a std::array of char*),
// with `member` a reference into `params` (const when params is).
#include <bdem/core/range.hpp>
#include <bdem/laws/cpm_bond.hpp>
#include <bdem/laws/cyclic_damage_bond.hpp>

#include <array>
#include <type_traits>

namespace bdem {

template <class Law>
struct ParamFields;  // specialised by each law that can be named in files

template <class Law>
concept NamedParams = requires(typename Law::Params& p) {
  ParamFields<Law>::visit(p, [](const char*, auto&, const auto&) {});
};

inline constexpr std::array<const char*, 2> softening_shape_names{"linear", "exponential"};

template <class S>
struct ParamFields<CyclicDamageBond<S>> {
  template <class P, class F>
    requires std::is_same_v<std::remove_const_t<P>, typename CyclicDamageBond<S>::Params>
  static void visit(P& p, F&& f) {
    f("E_b", p.E_b, positive());
    f("alpha", p.alpha, positive());
    f("sigma_t", p.sigma_t, positive());
    f("tension_softening", p.tension_softening, positive());
    f("sigma_c", p.sigma_c, positive());
    f("compression_softening", p.compression_softening, positive());
    f("rho_c", p.rho_c, closed(0, 1));
    f("cohesion", p.cohesion, positive());
    f("mu_b", p.mu_b, non_negative());
    f("shear_softening", p.shear_softening, positive());
    f("mu_r", p.mu_r, non_negative());
    f("w_c", p.w_c, closed(0, 1));
    f("compression_elastic_limit", p.compression_elastic_limit, Range{0, 1, false, true});
    f("compression_plastic_fraction", p.compression_plastic_fraction, closed(0, 1));
    f("tension_residual_opening", p.tension_residual_opening, half_open(0, 1));
    f("residual_compaction", p.residual_compaction, non_negative());
    f("crack_faces", p.crack_faces, Range{});
    f("cohesion_from_strength", p.cohesion_from_strength, Range{});
    f("break_tolerance", p.break_tolerance, Range{});
    f("softening", p.softening, softening_shape_names);
  }
};

template <class S>
struct ParamFields<CpmBond<S>> {
  // YADE's names (CpmMat, Law2_ScGeom_CpmPhys_Cpm); the ranges are those
  // of CpmBond::Params::validate, which checks the combinations.
  template <class P, class F>
    requires std::is_same_v<std::remove_const_t<P>, typename CpmBond<S>::Params>
  static void visit(P& p, F&& f) {
    f("young", p.young, positive());
    f("poisson", p.poisson, positive());
    f("sigmaT", p.sigmaT, non_negative());
    f("tanFrictionAngle", p.tanFrictionAngle, non_negative());
    f("epsCrackOnset", p.epsCrackOnset, positive());
    f("relDuctility", p.relDuctility, positive());
    f("damLaw", p.damLaw, closed(0, 1));
    f("omegaThreshold", p.omegaThreshold, positive());
    f("epsSoft", p.epsSoft, Range{});
    f("relKnSoft", p.relKnSoft, Range{});
    f("equivStrainShearContrib", p.equivStrainShearContrib, Range{});
    f("neverDamage", p.neverDamage, Range{});
  }
};

}  // namespace bdem
