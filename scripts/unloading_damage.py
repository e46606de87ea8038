#!/usr/bin/env python3
"""Unloading modulus against cumulative damage, cycle by cycle.

Reads RUN/cycles.csv (per cycle: the unloading point eps_un, sigma_un and
the unloading secant modulus E_un = (sigma_un - sigma_p) / (eps_un - eps_p),
rig/cycles.hpp), RUN/curve.csv (the bond counts of every row) and
RUN/crack_events.csv (the crack history). For cycle k the unloading point is
the first curve row of segment 2k - 1 (the turning row cycles.hpp takes);
at its step:

    broken fraction   = broken bonds / bonds at the start
                        (1 - intact_bonds / intact_bonds of the first row)
    damaged fraction  = bonds with any crack event up to that step (damaged,
                        open, closed, reopened or broken) / bonds at the start
    E_un / E0         E0: the initial modulus, summary.json "E" (the fit
                        over 10-40 % of f_c on the first loading), or, when
                        that is missing, the E_un of the first cycle
    d = 1 - E_un / E0 the stiffness damage

  scripts/unloading_damage.py RUN [--out FILE.csv]

Prints the table it plots; writes it to FILE.csv (default
RUN/unloading_damage.csv) for docs/plots/unloading_damage.gp:

  gnuplot -e "run='RUN'; png='unloading_damage.png'" docs/plots/unloading_damage.gp
"""
import argparse
import bisect
import csv
import json
import math
import os
import sys


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run", help="run folder with cycles.csv, curve.csv, crack_events.csv")
    ap.add_argument("--out", help="CSV written for the plot (default RUN/unloading_damage.csv)")
    a = ap.parse_args(argv)
    cycles = read_rows(f"{a.run}/cycles.csv")
    curve = read_rows(f"{a.run}/curve.csv")
    if not cycles:
        sys.exit(f"{a.run}/cycles.csv: no cycles (a monotonic or tension run?)")
    bonds0 = float(curve[0]["intact_bonds"])
    # First damage of each bond, from the crack history (steps ascending).
    first_seen = {}
    events_path = f"{a.run}/crack_events.csv"
    if os.path.exists(events_path):
        for e in read_rows(events_path):
            first_seen.setdefault(int(e["bond"]), int(e["step"]))
    damage_steps = sorted(first_seen.values())
    E0, E0_from = float("nan"), "summary.json E"
    try:
        E0 = float(json.load(open(f"{a.run}/summary.json"))["E"])
    except (OSError, KeyError, TypeError, ValueError):
        pass
    if not (E0 > 0):
        E0, E0_from = float(cycles[0]["E_un"]), "E_un of cycle 1"
    header = ("cycle,step,eps_un,sigma_un_MPa,E_un_GPa,E_un_over_E0,stiffness_damage,"
              "broken_fraction,damaged_fraction")
    out = a.out or f"{a.run}/unloading_damage.csv"
    print(f"# bonds at the start {bonds0:.0f}; E0 {E0 / 1e9:.3f} GPa ({E0_from})")
    print(header)
    with open(out, "w") as f:
        f.write(header + "\n")
        for c in cycles:
            k = int(float(c["cycle"]))
            turn = next((r for r in curve if int(float(r["segment"])) == 2 * k - 1), None)
            if turn is None:
                continue
            step = int(float(turn["step"]))
            broken = 1 - float(turn["intact_bonds"]) / bonds0
            damaged = bisect.bisect_right(damage_steps, step) / bonds0 if damage_steps else math.nan
            E_un = float(c["E_un"])
            line = (f"{k},{step},{float(c['eps_un']):.5e},{float(c['sigma_un']) / 1e6:.3f},{E_un / 1e9:.4f},"
                    f"{E_un / E0:.4f},{1 - E_un / E0:.4f},{broken:.5f},{damaged:.5f}")
            print(line)
            f.write(line + "\n")
    print(f"# written: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
