// lmp_bdem: LAMMPS with bdem's bond laws.
//
//   mpirun -np N lmp_bdem -in deck.lmp [LAMMPS options] [--events FILE]
//
// 1. Start MPI and a LAMMPS instance with the command line (-in, -var,
//    -log, ... are LAMMPS' own).
// 2. Register bdem's styles, as a plugin would (Debian's LAMMPS has no
//    PLUGIN package): bond_style bdem/cyclic and bdem/cpm, fix
//    bdem/bond_state and bdem/damping, compute bdem/bonds.
// 3. Run the input.
// 4. With --events FILE, gather every rank's breakages and write them, in
//    step and atom order, as CSV (rank 0).
#include "bond_bdem.hpp"
#include "compute_bdem_bonds.hpp"
#include "fix_bdem_bond_state.hpp"
#include "fix_bdem_damping.hpp"
#include "lammps_headers.hpp"

#include <bdem/laws/cpm_bond.hpp>
#include <bdem/laws/cyclic_damage_bond.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

namespace {

using namespace bdem::lammps;

template <class T>
LAMMPS_NS::Bond* make_bond(LAMMPS_NS::LAMMPS* lmp) { return new T(lmp); }
template <class T>
LAMMPS_NS::Fix* make_fix(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) { return new T(lmp, narg, arg); }
template <class T>
LAMMPS_NS::Compute* make_compute(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
  return new T(lmp, narg, arg);
}

void register_styles(LAMMPS_NS::LAMMPS* lmp) {
  (*lmp->force->bond_map)["bdem/cyclic"] = &make_bond<BondBdem<bdem::CyclicDamageBond<double>>>;
  (*lmp->force->bond_map)["bdem/cpm"] = &make_bond<BondBdem<bdem::CpmBond<double>>>;
  (*lmp->modify->fix_map)["bdem/bond_state"] = &make_fix<FixBdemBondState>;
  (*lmp->modify->fix_map)["bdem/damping"] = &make_fix<FixBdemDamping>;
  (*lmp->modify->compute_map)["bdem/bonds"] = &make_compute<ComputeBdemBonds>;
}

// Every rank's events on rank 0, sorted (the order does not depend on the
// decomposition).
void write_events(LAMMPS_NS::LAMMPS* lmp, const std::string& file) {
  std::vector<BondEvent> mine;
  if (auto* b = dynamic_cast<BondBdemBase*>(lmp->force->bond)) mine = b->events;
  int rank = 0, size = 1;
  MPI_Comm_rank(lmp->world, &rank);
  MPI_Comm_size(lmp->world, &size);
  const int bytes = int(mine.size() * sizeof(BondEvent));
  std::vector<int> counts(size), offsets(size);
  MPI_Gather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, lmp->world);
  int total = 0;
  for (int r = 0; r < size; ++r) {
    offsets[r] = total;
    total += counts[r];
  }
  std::vector<BondEvent> all(rank == 0 ? std::size_t(total) / sizeof(BondEvent) : 0);
  MPI_Gatherv(mine.data(), bytes, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, 0,
              lmp->world);
  if (rank != 0) return;
  std::sort(all.begin(), all.end(), [](const BondEvent& a, const BondEvent& b) {
    return std::tie(a.step, a.atom1, a.atom2) < std::tie(b.step, b.atom1, b.atom2);
  });
  std::FILE* f = std::fopen(file.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "lmp_bdem: cannot write %s\n", file.c_str());
    return;
  }
  std::fprintf(f, "step,atom1,atom2,bond_type,mode,crack_face\n");
  for (const auto& e : all)
    std::fprintf(f, "%lld,%lld,%lld,%d,%s,%d\n", (long long)e.step, (long long)e.atom1, (long long)e.atom2,
                 e.type, bdem::to_string(bdem::BondFailure(e.mode)), e.crack_face);
  std::fclose(f);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  std::string events;
  std::vector<char*> args;
  for (int k = 0; k < argc; ++k) {
    if (std::string(argv[k]) == "--events" && k + 1 < argc) {
      events = argv[++k];
      continue;
    }
    args.push_back(argv[k]);
  }
  int status = 0;
  {
    auto* lmp = new LAMMPS_NS::LAMMPS(int(args.size()), args.data(), MPI_COMM_WORLD);
    register_styles(lmp);
    lmp->input->file();
    if (!events.empty()) write_events(lmp, events);
    delete lmp;
  }
  MPI_Finalize();
  return status;
}
