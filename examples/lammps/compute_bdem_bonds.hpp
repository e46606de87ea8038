#pragma once
// compute bdem/bonds: counts of bdem's bond style, summed over the ranks.
//
//   compute ID all bdem/bonds      ->  c_ID[1] bonds computed at the last step
//                                      c_ID[2] of them damaged (damage > 0)
//                                      c_ID[3] breakages so far
//
// For thermo output and fix print (the curve columns of bdem's rigs).
#include "bond_bdem.hpp"
#include "lammps_headers.hpp"

#include <lammps/compute.h>

namespace bdem::lammps {

class ComputeBdemBonds : public LAMMPS_NS::Compute {
public:
  ComputeBdemBonds(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) : Compute(lmp, narg, arg) {
    if (narg != 3) error->all(FLERR, std::string("Illegal compute bdem/bonds command: compute ID all bdem/bonds"));
    vector_flag = 1;
    size_vector = 3;
    extvector = 0;
    vector = values_;
  }
  void init() override {
    bond_ = dynamic_cast<BondBdemBase*>(force->bond);
    if (!bond_) error->all(FLERR, std::string("compute bdem/bonds needs a bdem bond style"));
  }
  void compute_vector() override {
    invoked_vector = update->ntimestep;
    double mine[3] = {double(bond_->computed), double(bond_->damaged), double(bond_->events.size())};
    MPI_Allreduce(mine, values_, 3, MPI_DOUBLE, MPI_SUM, world);
  }

private:
  BondBdemBase* bond_ = nullptr;
  double values_[3] = {0, 0, 0};
};

}  // namespace bdem::lammps
