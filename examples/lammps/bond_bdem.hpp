#pragma once
// bond_style bdem/cyclic, bdem/cpm: bdem's bond laws as LAMMPS bond styles.
//
//   bond_style bdem/cyclic [lambda_b L]
//   bond_coeff TYPE name value name value ...   (the law's Params by name)
//
// Per bond and step the same code as bdem's engine: the pair frame and the
// objective shear-displacement update of parallel/pair_kinematics.hpp, the
// strains (|d| - L0) / L0 and u_s / L0, the law's respond(), the force
// -A (sigma_n n + tau) at the contact point, its torques. The geometry is
// bdem's Eq. 1 bond (packing/bonding.hpp): L0 the distance when the bond is
// first computed (the data file's positions), A = pi (lambda_b min(r_i,
// r_j))^2, the contact point dividing d_ij in the ratio r_i : r_j.
//
// History (L0, A, branch, u_s, the law's State) lives in fix
// bdem/bond_state (fix_bdem_bond_state.hpp), which the style creates, so
// it migrates with the owning atom and goes into restart files.
//
// Needs: atom_style with radius, rmass, omega and torque (hybrid sphere
// bond), newton_bond on (each bond is computed once, on the rank of its
// owning atom: breakage is decided once), comm_modify vel yes (the ghosts'
// velocities and spins), a ghost cutoff longer than the longest bond.
//
// A bond the law breaks is recorded (step, atom IDs, type, mode); without
// a crack face (BondStress::crack_face) its type is set to 0 so that LAMMPS
// drops it at the next neighbour build and it is not computed again; with
// one it stays, as in bdem's engine. No energy or virial is tallied.
#include "fix_bdem_bond_state.hpp"
#include "lammps_headers.hpp"
#include "law_fields.hpp"

#include <bdem/parallel/pair_kinematics.hpp>
#include <bdem/core/vector.hpp>
#include <bdem/laws/concepts.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace bdem::lammps {

struct BondEvent {
  std::int64_t step = 0;
  std::int64_t atom1 = 0, atom2 = 0;  // atom IDs
  int type = 0;                       // LAMMPS bond type (bdem's phase pair + 1)
  int mode = 0;                       // BondFailure
  int crack_face = 0;
};

// What lmp_bdem reads from any bdem bond style (the law aside).
class BondBdemBase : public LAMMPS_NS::Bond {
public:
  using LAMMPS_NS::Bond::Bond;
  std::vector<BondEvent> events;       // breakages on this rank
  std::int64_t damaged = 0;            // bonds of this rank with damage > 0 at the last step
  std::int64_t computed = 0;           // bonds computed at the last step on this rank
};

template <class Law>
class BondBdem : public BondBdemBase {
  using Params = typename Law::Params;
  using State = typename Law::State;
  static_assert(std::is_trivially_copyable_v<State> && sizeof(State) % sizeof(double) == 0,
                "the law's State is stored as doubles");
  static_assert(std::is_trivially_copyable_v<Params>, "Params are written to restart files as bytes");
  // Record layout: set flag, L0, A, branch_i, u_s (3), the State.
  static constexpr int kSet = 0, kLength = 1, kArea = 2, kBranch = 3, kShear = 4, kState = 7;
  static constexpr int record_size = kState + int(sizeof(State) / sizeof(double));

public:
  explicit BondBdem(LAMMPS_NS::LAMMPS* lmp) : BondBdemBase(lmp) { writedata = 0; }
  ~BondBdem() override {
    if (allocated) memory->destroy(setflag);
  }

  void settings(int narg, char** arg) override {
    for (int k = 0; k < narg; k += 2) {
      if (k + 1 >= narg || std::strcmp(arg[k], "lambda_b") != 0)
        error->all(FLERR, std::string("bond_style bdem/*: the only setting is lambda_b L"));
      lambda_b_ = LAMMPS_NS::utils::numeric(FLERR, arg[k + 1], false, lmp);
      if (!(lambda_b_ > 0)) error->all(FLERR, std::string("bond_style bdem/*: lambda_b must be > 0"));
    }
  }

  void coeff(int narg, char** arg) override {
    if (narg < 1) error->all(FLERR, std::string("bond_coeff TYPE name value ..."));
    allocate();
    int lo = 0, hi = 0;
    LAMMPS_NS::utils::bounds(FLERR, arg[0], 1, atom->nbondtypes, lo, hi, error);
    std::vector<std::string> words(arg + 1, arg + narg);
    for (int t = lo; t <= hi; ++t) {
      Params p = params_[t];
      try {
        set_fields<Law>(p, words);
        p.validate("bond_coeff " + std::to_string(t));
      } catch (const std::exception& e) {
        error->all(FLERR, std::string("bond_coeff: ") + e.what());
      }
      params_[t] = p;
      setflag[t] = 1;
    }
  }

  void init_style() override {
    if (!force->newton_bond) error->all(FLERR, std::string("bond_style bdem/*: needs newton_bond on"));
    if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
      error->all(FLERR, std::string("bond_style bdem/*: needs atom_style hybrid sphere bond"));
    if (!comm->ghost_velocity) error->all(FLERR, std::string("bond_style bdem/*: needs comm_modify vel yes"));
    const int k = modify->find_fix("BDEM_BOND_STATE");
    if (k < 0)
      state_ = dynamic_cast<FixBdemBondState*>(
          modify->add_fix("BDEM_BOND_STATE all bdem/bond_state " + std::to_string(record_size)));
    else
      state_ = dynamic_cast<FixBdemBondState*>(modify->fix[k]);
    if (!state_ || state_->per_bond() != record_size)
      error->all(FLERR, std::string("bond_style bdem/*: fix BDEM_BOND_STATE is not this law's"));
  }

  void compute(int eflag, int vflag) override {
    ev_init(eflag, vflag);
    double** x = atom->x;
    double** v = atom->v;
    double** w = atom->omega;
    double** f = atom->f;
    double** t = atom->torque;
    const double* radius = atom->radius;
    const LAMMPS_NS::tagint* tag = atom->tag;
    int** bondlist = neighbor->bondlist;
    const double dt = update->dt;
    auto vec = [](const double* a) { return Vec3<double>(a[0], a[1], a[2]); };
    damaged = 0;
    computed = 0;
    for (int n = 0; n < neighbor->nbondlist; ++n) {
      const int i = bondlist[n][0], j = bondlist[n][1], type = bondlist[n][2];
      if (type <= 0) continue;
      const int m = slot(i, tag[j]);
      if (m < 0) error->one(FLERR, std::string("bdem bond: bond not found on its owning atom"));
      double* rec = state_->record(i, m);
      if (rec[kSet] == 0) start(rec, x[i], x[j], radius[i], radius[j]);
      const PairFrame<double> frame =
          pair_frame(vec(x[i]), vec(x[j]), vec(v[i]), vec(v[j]), vec(w[i]), vec(w[j]), rec[kBranch]);
      Vec3<double> u(rec[kShear], rec[kShear + 1], rec[kShear + 2]);
      // At a run's setup LAMMPS recomputes the forces of the present
      // configuration: no time passes, so nothing is advanced or kept.
      const bool setup = update->setupflag != 0;
      if (!setup) advance_shear_displacement(u, frame, vec(w[i]), vec(w[j]), dt);
      const double l0 = rec[kLength];
      BondStrain<double> e{(frame.distance - l0) / l0, u / l0};
      State s;
      std::memcpy(static_cast<void*>(&s), rec + kState, sizeof(State));  // State: trivially copyable
      const BondStress<double> out = Law::respond(params_[type], s, e);
      if (!setup) {
        std::memcpy(rec + kState, &s, sizeof(State));
        const Vec3<double> us = e.shear * l0;
        for (int k = 0; k < 3; ++k) rec[kShear + k] = us[k];
      }
      const double area = rec[kArea];
      const Vec3<double> force_j = -area * (out.normal * frame.normal + out.shear);
      const Vec3<double> torque_j = frame.arm_j.cross(force_j), torque_i = frame.arm_i.cross(force_j);
      for (int k = 0; k < 3; ++k) {
        f[j][k] += force_j[k];
        f[i][k] -= force_j[k];
        t[j][k] += torque_j[k];
        t[i][k] -= torque_i[k];
      }
      ++computed;
      damaged += out.damage > 0;
      if (out.failure != BondFailure::none && !setup) [[unlikely]] {
        events.push_back({std::int64_t(update->ntimestep), std::int64_t(tag[i]), std::int64_t(tag[j]), type,
                          int(out.failure), out.crack_face ? 1 : 0});
        if (!out.crack_face) {
          atom->bond_type[i][m] = 0;  // off: dropped at the next neighbour build
          bondlist[n][2] = 0;
        }
      }
    }
  }

  double equilibrium_distance(int) override { return 0.0; }
  double single(int, double, int, int, double&) override {
    error->all(FLERR, std::string("bond_style bdem/*: single() is not supported"));
    return 0.0;
  }
  void write_restart(FILE* fp) override {
    fwrite(&lambda_b_, sizeof(double), 1, fp);
    fwrite(&params_[1], sizeof(Params), atom->nbondtypes, fp);
    fwrite(&setflag[1], sizeof(int), atom->nbondtypes, fp);
  }
  void read_restart(FILE* fp) override {
    allocate();
    if (comm->me == 0) {
      auto ok = [&](std::size_t got, std::size_t want) {
        if (got != want) error->one(FLERR, std::string("bdem bond: truncated restart file"));
      };
      ok(fread(&lambda_b_, sizeof(double), 1, fp), 1);
      ok(fread(&params_[1], sizeof(Params), atom->nbondtypes, fp), std::size_t(atom->nbondtypes));
      ok(fread(&setflag[1], sizeof(int), atom->nbondtypes, fp), std::size_t(atom->nbondtypes));
    }
    MPI_Bcast(&lambda_b_, 1, MPI_DOUBLE, 0, world);
    MPI_Bcast(&params_[1], int(sizeof(Params)) * atom->nbondtypes, MPI_BYTE, 0, world);
    MPI_Bcast(&setflag[1], atom->nbondtypes, MPI_INT, 0, world);
  }

private:
  void allocate() {
    if (allocated) return;
    allocated = 1;
    const int n = atom->nbondtypes;
    memory->create(setflag, n + 1, "bond:setflag");
    for (int k = 0; k <= n; ++k) setflag[k] = 0;
    params_.assign(std::size_t(n) + 1, Params{});
  }
  // Slot of the bond to `partner` among those atom i owns.
  int slot(int i, LAMMPS_NS::tagint partner) const {
    const int nb = atom->num_bond[i];
    const LAMMPS_NS::tagint* to = atom->bond_atom[i];
    for (int m = 0; m < nb; ++m)
      if (to[m] == partner) return m;
    return -1;
  }
  // The bond's geometry at its first evaluation (packing/bonding.hpp).
  void start(double* rec, const double* xi, const double* xj, double ri, double rj) const {
    const double d0 = xj[0] - xi[0], d1 = xj[1] - xi[1], d2 = xj[2] - xi[2];
    const double r_bond = lambda_b_ * std::min(ri, rj);
    rec[kSet] = 1;
    rec[kLength] = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
    rec[kArea] = pi<double> * r_bond * r_bond;
    rec[kBranch] = ri / (ri + rj);
    rec[kShear] = rec[kShear + 1] = rec[kShear + 2] = 0;
    const State fresh{};
    std::memcpy(rec + kState, &fresh, sizeof(State));
  }

  double lambda_b_ = 1.0;
  std::vector<Params> params_;
  FixBdemBondState* state_ = nullptr;
};

}  // namespace bdem::lammps
