#pragma once
// The energy books of a run: what the last step stores, and what was done
// and dissipated since the start (balance_error() closes them).
namespace bdem {

// Energies of the last step (stored) and since the start (cumulative).
template <class S>
struct EnergyLedger {
  S bond_stored = S(0);
  S contact_stored = S(0);
  S kinetic = S(0);
  S damping_dissipated = S(0);
  S friction_dissipated = S(0);
  S gravity_work = S(0);
  S boundary_work = S(0);   // work of the boundaries on the sample (platens)
  S bond_work = S(0);       // work done on the bonds (intact and broken)
  S boundary_stored = S(0); // elastic energy in boundary contacts, set by boundaries

  // Energy dissipated by bond damage: work on the bonds not stored in them.
  S bond_dissipated() const { return bond_work - bond_stored; }
  // External work minus everything it went into; ~0 when the books close.
  S balance_error() const {
    return boundary_work + gravity_work -
           (kinetic + bond_work + contact_stored + boundary_stored + damping_dissipated +
            friction_dissipated);
  }
};

}  // namespace bdem
