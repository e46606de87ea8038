#!/usr/bin/env python3
"""A cyclic compression run's cycles beside published relations for plain concrete.

  scripts/cyclic_relations.py CYCLIC_DIR [MONOTONIC_DIR]

Reads CYCLIC_DIR/cycles.csv (eps_un, sigma_un, eps_p, E_un per cycle) and
the initial modulus E_0 and strain at peak eps_c of MONOTONIC_DIR/summary.json
(default: the cyclic run's own summary.json). Prints, per cycle, the plastic
strain and the unloading secant modulus against:
  Karsan & Jirsa (1969):     eps_p/eps_c = 0.145 x^2 + 0.13 x,   x = eps_un/eps_c
  Palermo & Vecchio (2003):  eps_p/eps_c = 0.166 x^2 + 0.132 x
  Mander, Priestley & Park (1988): eps_a = a sqrt(eps_un eps_c),
      a = max(eps_c / (eps_c + eps_un), 0.09 eps_un / eps_c),
      E_sec = (sigma_un + E_0 eps_a) / (eps_un + eps_a),
      eps_p = eps_un - sigma_un / E_sec
(Mander's relations take the run's own sigma_un.) Writes
CYCLIC_DIR/cyclic_relations.csv.
"""
import csv
import json
import math
import sys


def main(cyclic, monotonic):
    with open(f"{cyclic}/cycles.csv") as f:
        cycles = list(csv.DictReader(f))
    with open(f"{monotonic}/summary.json") as f:
        s = json.load(f)
    E0, ec = s["E"], s["eps_c"]
    out = []
    for c in cycles:
        eun, sun, ep, Eun = (float(c[k]) for k in ("eps_un", "sigma_un", "eps_p", "E_un"))
        x = eun / ec
        a = max(ec / (ec + eun), 0.09 * eun / ec)
        ea = a * math.sqrt(eun * ec)
        Esec = (sun + E0 * ea) / (eun + ea)
        out.append({
            "cycle": c["cycle"], "eps_un/eps_c": x, "sigma_un_MPa": sun / 1e6,
            "eps_p/eps_c": ep / ec,
            "karsan_jirsa": 0.145 * x * x + 0.13 * x,
            "palermo_vecchio": 0.166 * x * x + 0.132 * x,
            "mander": (eun - sun / Esec) / ec,
            "E_un/E_0": Eun / E0, "mander_E_un/E_0": Esec / E0,
        })
    with open(f"{cyclic}/cyclic_relations.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(out[0].keys()))
        w.writeheader()
        w.writerows(out)
    print(f"E_0 {E0 / 1e9:.2f} GPa, eps_c {ec:.4e} (from {monotonic}/summary.json)")
    print("| eps_un/eps_c | sigma_un [MPa] | eps_p/eps_c bdem | Karsan-Jirsa | Palermo-Vecchio | Mander | E_un/E_0 bdem | Mander |")
    print("|---|---|---|---|---|---|---|---|")
    for r in out:
        print(f"| {r['eps_un/eps_c']:.2f} | {r['sigma_un_MPa']:.2f} | {r['eps_p/eps_c']:.3f} | "
              f"{r['karsan_jirsa']:.3f} | {r['palermo_vecchio']:.3f} | {r['mander']:.3f} | "
              f"{r['E_un/E_0']:.3f} | {r['mander_E_un/E_0']:.3f} |")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2] if len(sys.argv) == 3 else sys.argv[1])
