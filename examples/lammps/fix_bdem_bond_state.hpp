#pragma once
// fix bdem/bond_state: the history of bdem's bonds inside LAMMPS.
//
//   fix ID all bdem/bond_state N
//
// LAMMPS keeps a bond with the atom that owns it (atom1 of the data file's
// Bonds line, newton_bond on), slot m of atom->bond_atom[i]. This fix keeps
// N doubles per slot beside it, in a per-atom array that travels with the
// atom: exchanged when the atom migrates to another rank, written to and
// read from restart files, copied when LAMMPS sorts atoms (as the
// bond-history fixes of LAMMPS do). The bond style (bond_bdem.hpp) decides
// what the N values mean; a record whose first value is 0 is unset.
//
// Bonds created or deleted during a run (fix bond/create) are not
// supported: the slots would move under the records.
#include "lammps_headers.hpp"

#include <cstring>

namespace bdem::lammps {

class FixBdemBondState : public LAMMPS_NS::Fix {
public:
  FixBdemBondState(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) : Fix(lmp, narg, arg) {
    if (narg != 4) error->all(FLERR, std::string("Illegal fix bdem/bond_state command: fix ID all bdem/bond_state N"));
    per_bond_ = LAMMPS_NS::utils::inumeric(FLERR, arg[3], false, lmp);
    if (per_bond_ < 1) error->all(FLERR, std::string("fix bdem/bond_state: N must be >= 1"));
    if (!atom->molecular) error->all(FLERR, std::string("fix bdem/bond_state needs an atom style with bonds"));
    slots_ = atom->bond_per_atom;
    restart_peratom = 1;
    create_attribute = 1;
    maxexchange = per_bond_ * slots_;
    grow_arrays(atom->nmax);
    atom->add_callback(LAMMPS_NS::Atom::GROW);
    atom->add_callback(LAMMPS_NS::Atom::RESTART);
    for (int i = 0; i < atom->nlocal; ++i) std::memset(store_[i], 0, sizeof(double) * width());
  }
  ~FixBdemBondState() override {
    atom->delete_callback(id, LAMMPS_NS::Atom::GROW);
    atom->delete_callback(id, LAMMPS_NS::Atom::RESTART);
    memory->destroy(store_);
  }
  int setmask() override { return 0; }

  // The record of slot m of local atom i (N doubles).
  double* record(int i, int m) { return store_[i] + std::size_t(m) * std::size_t(per_bond_); }
  int per_bond() const { return per_bond_; }

  void grow_arrays(int nmax) override { memory->grow(store_, nmax, width(), "bdem/bond_state:store"); }
  void copy_arrays(int i, int j, int) override {
    std::memcpy(store_[j], store_[i], sizeof(double) * width());
  }
  void set_arrays(int i) override { std::memset(store_[i], 0, sizeof(double) * width()); }
  int pack_exchange(int i, double* buf) override {
    std::memcpy(buf, store_[i], sizeof(double) * width());
    return width();
  }
  int unpack_exchange(int nlocal, double* buf) override {
    std::memcpy(store_[nlocal], buf, sizeof(double) * width());
    return width();
  }
  int pack_restart(int i, double* buf) override {
    buf[0] = width() + 1;  // LAMMPS' restart convention: the count first
    std::memcpy(buf + 1, store_[i], sizeof(double) * width());
    return width() + 1;
  }
  void unpack_restart(int nlocal, int nth) override {
    double** extra = atom->extra;
    int m = 0;
    for (int k = 0; k < nth; ++k) m += int(extra[nlocal][m]);
    std::memcpy(store_[nlocal], &extra[nlocal][m + 1], sizeof(double) * width());
  }
  int maxsize_restart() override { return width() + 1; }
  int size_restart(int) override { return width() + 1; }
  double memory_usage() override { return double(atom->nmax) * width() * sizeof(double); }

private:
  int width() const { return per_bond_ * slots_; }
  int per_bond_ = 0, slots_ = 0;
  double** store_ = nullptr;
};

}  // namespace bdem::lammps
