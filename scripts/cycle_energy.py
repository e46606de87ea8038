#!/usr/bin/env python3
"""Dissipated energy per cycle, split by mechanism, from a run's curve.csv.

  scripts/cycle_energy.py RUN_DIR        writes RUN_DIR/cycle_energy.csv, prints it

A cycle runs from one reload (the `cycle` column's change) to the next.
Mechanisms [J], from the rig's energy books (curve.csv columns):
  bond_damage    damage_dissipation - bond_plastic_dissipation - bond_slip_dissipation
  bond_plastic   work of the bond stresses on their plastic normal strains
  bond_slip      work of the bond (and crack-face) shear stresses on slip
  contact_slip   friction_dissipation (contacts and platens)
  damping        damping_dissipation (numerical, local damping)
plus the external work of the cycle and the share of each mechanism in the
sum. The plastic and slip books are those of the laws that keep them
(CyclicDamageBond); other laws give zeros there and all in bond_damage.
"""
import csv
import sys

MECHANISMS = ["bond_damage", "bond_plastic", "bond_slip", "contact_slip", "damping"]


def books(r):
    plastic = float(r.get("bond_plastic_dissipation", 0) or 0)
    slip = float(r.get("bond_slip_dissipation", 0) or 0)
    return {
        "bond_damage": float(r["damage_dissipation"]) - plastic - slip,
        "bond_plastic": plastic,
        "bond_slip": slip,
        "contact_slip": float(r["friction_dissipation"]),
        "damping": float(r["damping_dissipation"]),
        "external_work": float(r["external_work"]),
    }


def main(folder):
    with open(f"{folder}/curve.csv") as f:
        rows = list(csv.DictReader(row for row in f if not row.startswith("#")))
    if not rows:
        sys.exit(f"{folder}/curve.csv: no rows")
    starts = [0] + [k for k in range(1, len(rows)) if rows[k]["cycle"] != rows[k - 1]["cycle"]]
    ends = starts[1:] + [len(rows) - 1]
    out = []
    for a, b in zip(starts, ends):
        first, last = books(rows[a]), books(rows[b])
        d = {k: last[k] - first[k] for k in last}
        total = sum(d[m] for m in MECHANISMS)
        row = {"cycle": rows[a]["cycle"], "strain_from": float(rows[a]["strain"]),
               "strain_to_max": max(float(r["strain"]) for r in rows[a:b + 1])}
        row.update(d)
        for m in MECHANISMS:
            row[m + "_share"] = d[m] / total if total > 0 else 0.0
        out.append(row)
    names = list(out[0].keys())
    with open(f"{folder}/cycle_energy.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=names)
        w.writeheader()
        w.writerows(out)
    print("cycle  max strain  external [J]  " + "  ".join(f"{m:>12s}" for m in MECHANISMS))
    for r in out:
        print(f"{r['cycle']:>5s}  {r['strain_to_max']:.3e}  {r['external_work']:12.4e}  " +
              "  ".join(f"{r[m]:9.3e} {100 * r[m + '_share']:2.0f}%" for m in MECHANISMS))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
