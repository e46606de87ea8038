#pragma once
// fix bdem/damping: bdem's local (Cundall) damping, for fix nve/sphere.
//
//   fix ID group bdem/damping ALPHA
//
// Each force and torque component is reduced by ALPHA |f| in the direction
// of the velocity (spin) component at the full step, as bdem's Leapfrog
// (integrate/leapfrog.hpp) does: f_k -= ALPHA |f_k| sign(v_k + dt f_k / 2m).
// In post_force nve/sphere's velocity is the half step's, v_{n+1/2}, so
// v + dt f / 2m is v_{n+1}, the one bdem's leapfrog takes the sign of.
// Define it after any fix that sets forces (setforce): bdem applies its
// boundaries before the damping.
#include "lammps_headers.hpp"

#include <cmath>

namespace bdem::lammps {

class FixBdemDamping : public LAMMPS_NS::Fix {
public:
  FixBdemDamping(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
    if (narg != 4) error->all(FLERR, std::string("Illegal fix bdem/damping command: fix ID group bdem/damping ALPHA"));
    alpha_ = LAMMPS_NS::utils::numeric(FLERR, arg[3], false, lmp);
    if (!(alpha_ >= 0 && alpha_ < 1)) error->all(FLERR, std::string("fix bdem/damping: ALPHA must lie in [0, 1)"));
    if (!atom->omega_flag || !atom->torque_flag || !atom->rmass_flag)
      error->all(FLERR, std::string("fix bdem/damping needs atom_style sphere (omega, torque)"));
  }
  int setmask() override { return LAMMPS_NS::FixConst::POST_FORCE; }
  void setup(int vflag) override { post_force(vflag); }
  void post_force(int) override {
    double** f = atom->f;
    double** t = atom->torque;
    double** v = atom->v;
    double** w = atom->omega;
    const double* m = atom->rmass;
    const double* r = atom->radius;
    const int* mask = atom->mask;
    const double half_dt = 0.5 * update->dt;
    for (int i = 0; i < atom->nlocal; ++i) {
      if (!(mask[i] & groupbit)) continue;
      const double inertia = 0.4 * m[i] * r[i] * r[i];  // solid sphere, as nve/sphere
      for (int k = 0; k < 3; ++k) {
        f[i][k] -= alpha_ * std::abs(f[i][k]) * sign(v[i][k] + half_dt * f[i][k] / m[i]);
        t[i][k] -= alpha_ * std::abs(t[i][k]) * sign(w[i][k] + half_dt * t[i][k] / inertia);
      }
    }
  }

private:
  static double sign(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }
  double alpha_ = 0;
};

}  // namespace bdem::lammps
