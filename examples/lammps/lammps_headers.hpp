#pragma once
// The LAMMPS headers bdem's styles use, behind one include.
//
// Debian 12's liblammps-dev (LAMMPS 29 Sep 2021) calls
// fmt::make_args_checked from its public headers, which fmt 9 (libfmt-dev)
// no longer has; it only built a format_args from the arguments, which is
// what this shim does. It must be seen before the first LAMMPS header.
// The templated message functions (error->all(FLERR, "fmt {}", x)) would
// link against the fmt bundled inside liblammps, whose headers Debian does
// not ship: pass messages as std::string, which picks the plain overloads.
#include <fmt/format.h>

#if FMT_VERSION >= 90000
namespace fmt {
template <typename... Args, typename S>
inline auto make_args_checked(const S&, const Args&... args) {
  return fmt::make_format_args(args...);
}
}  // namespace fmt
#endif

#include <mpi.h>

#include <lammps/atom.h>
#include <lammps/bond.h>
#include <lammps/comm.h>
#include <lammps/domain.h>
#include <lammps/error.h>
#include <lammps/fix.h>
#include <lammps/force.h>
#include <lammps/input.h>
#include <lammps/lammps.h>
#include <lammps/memory.h>
#include <lammps/modify.h>
#include <lammps/neighbor.h>
#include <lammps/update.h>
#include <lammps/utils.h>
