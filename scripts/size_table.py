#!/usr/bin/env python3
"""Scatter between packing seeds and the size effect, from scripts/size_runs.sh.

  scripts/size_table.py OUT [KEEP]

Reads OUT/<kind>_<D>x<H>_s<seed>/ (summary.json, curve.csv, cycles.csv)
and prints, per run and per size (mean, sample standard deviation and
coefficient of variation over the seeds):
  monotonic: E, f_c, eps_c, nu, the branch at 1.5 / 2 / 2.5 / 3 eps_c
             (stress / f_c, at multiples of the run's own eps_c);
  cyclic:    unloading strain, plastic strain and unloading modulus of the
             cycles from 0.5 and 1.0 x 2.2e-3 (eps_un / eps_c, eps_p / eps_c,
             E_un / E_0 of the same seed's monotonic run), and the envelope
             against that monotonic curve at 1.0 and 1.5 eps_c.
(wall_s, the run time, is listed per run only: it depends on the load.)
With KEEP, copies each run's summary.json and cycles.csv to KEEP/<run>/
and writes KEEP/size_runs.csv (one row per run) and KEEP/size_scatter.csv.
"""
import csv
import json
import math
import os
import re
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_envelope import curve, envelope, interpolate  # noqa: E402

RUN = re.compile(r"^(monotonic|cyclic)_([0-9.]+)x([0-9.]+)_s([0-9]+)$")


def monotonic_row(folder):
    s = json.load(open(f"{folder}/summary.json"))
    e, sig = curve(folder)
    row = {"E_GPa": s["E"] / 1e9, "f_c_MPa": s["f_c"] / 1e6, "eps_c": s["eps_c"], "nu": s["nu"],
           "particles": s["particles"], "bonds": s["bonds"], "wall_s": s["wall_time_s"]}
    for m in (1.5, 2.0, 2.5, 3.0):
        v = interpolate(e, sig, m * s["eps_c"])
        row[f"branch_{m:g}"] = v / s["f_c"] if v is not None else float("nan")
    return row, s, (e, sig)


def cyclic_row(folder, mono):
    s = json.load(open(f"{folder}/summary.json"))
    with open(f"{folder}/cycles.csv") as f:
        cycles = list(csv.DictReader(f))
    row = {"particles": s["particles"], "bonds": s["bonds"], "wall_s": s["wall_time_s"]}
    if mono is None:
        return row
    ms, (me, msig) = mono
    E0, ec = ms["E"], ms["eps_c"]
    for c in cycles[:2]:
        k = c["cycle"]
        row[f"eps_un/eps_c_{k}"] = float(c["eps_un"]) / ec
        row[f"eps_p/eps_c_{k}"] = float(c["eps_p"]) / ec
        row[f"E_un/E_0_{k}"] = float(c["E_un"]) / E0
    ee, es = envelope(*curve(folder))
    for m in (1.0, 1.5):
        a, b = interpolate(ee, es, m * ec), interpolate(me, msig, m * ec)
        row[f"envelope_{m:g}"] = (a - b) / b if a is not None and b else float("nan")
    return row


def stats(values):
    v = [x for x in values if not math.isnan(x)]
    if not v:
        return float("nan"), float("nan")
    mean = sum(v) / len(v)
    sd = math.sqrt(sum((x - mean) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else float("nan")
    return mean, sd


def markdown(scatter):
    """The per-size means and standard deviations as a Markdown table."""
    def cell(kind, size, q, scale=1.0, digits=3):
        for r in scatter:
            if (r["kind"], r["size_mm"], r["quantity"]) == (kind, size, q) and not math.isnan(r["mean"]):
                sd = "" if math.isnan(r["sd"]) else f" +- {r['sd'] * scale:.{digits}g}"
                return f"{r['mean'] * scale:.{digits}g}{sd}"
        return "-"
    sizes = sorted({r["size_mm"] for r in scatter}, key=lambda x: float(x.split("x")[0]))
    cols = [("monotonic", "E_GPa", 1, 3), ("monotonic", "f_c_MPa", 1, 3), ("monotonic", "eps_c", 1e3, 3),
            ("monotonic", "nu", 1, 2), ("monotonic", "branch_1.5", 1, 2), ("monotonic", "branch_2", 1, 2),
            ("cyclic", "eps_p/eps_c_1", 1, 2), ("cyclic", "eps_p/eps_c_2", 1, 2),
            ("cyclic", "E_un/E_0_2", 1, 2), ("cyclic", "envelope_1", 100, 2), ("cyclic", "envelope_1.5", 100, 2)]
    print("| size [mm] | seeds (mono / cyclic) | E [GPa] | f_c [MPa] | eps_c [1e-3] | nu | sigma/f_c at 1.5 eps_c "
          "| at 2 eps_c | eps_p/eps_c cycle 1 | cycle 2 | E_un/E_0 cycle 2 | envelope at eps_c [%] | at 1.5 eps_c [%] |")
    print("|" + "---|" * 13)
    for size in sizes:
        n = {k: max([r["seeds"] for r in scatter if r["kind"] == k and r["size_mm"] == size], default=0)
             for k in ("monotonic", "cyclic")}
        print(f"| {size} | {n['monotonic']} / {n['cyclic']} | " +
              " | ".join(cell("monotonic" if k == "monotonic" else "cyclic", size, q, sc, d) for k, q, sc, d in cols) + " |")


def main(out, keep):
    runs = {}
    for name in sorted(os.listdir(out)):
        m = RUN.match(name)
        if m and os.path.isfile(f"{out}/{name}/summary.json"):
            runs[(m[1], float(m[2]), float(m[3]), int(m[4]))] = f"{out}/{name}"
    rows, mono = [], {}
    for (kind, d, h, seed), folder in sorted(runs.items()):
        if kind == "monotonic":
            r, s, c = monotonic_row(folder)
            mono[(d, h, seed)] = (s, c)
            rows.append({"kind": kind, "size_mm": f"{d * 1e3:g}x{h * 1e3:g}", "seed": seed, **r})
    for (kind, d, h, seed), folder in sorted(runs.items()):
        if kind == "cyclic":
            r = cyclic_row(folder, mono.get((d, h, seed)))
            rows.append({"kind": kind, "size_mm": f"{d * 1e3:g}x{h * 1e3:g}", "seed": seed, **r})
    scatter = []
    for kind in ("monotonic", "cyclic"):
        for size in sorted({r["size_mm"] for r in rows if r["kind"] == kind}, key=lambda x: float(x.split("x")[0])):
            group = [r for r in rows if r["kind"] == kind and r["size_mm"] == size]
            keys = [k for k in group[0] if k not in ("kind", "size_mm", "seed", "wall_s")]
            for k in keys:
                mean, sd = stats([r.get(k, float("nan")) for r in group])
                scatter.append({"kind": kind, "size_mm": size, "seeds": len(group), "quantity": k,
                                "mean": mean, "sd": sd, "cv_percent": 100 * sd / abs(mean) if mean else float("nan")})
    for r in rows:
        print(", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in r.items()))
    print("kind,size_mm,seeds,quantity,mean,sd,cv_percent")
    for s in scatter:
        print(f"{s['kind']},{s['size_mm']},{s['seeds']},{s['quantity']},{s['mean']:.5g},{s['sd']:.3g},{s['cv_percent']:.2f}")
    markdown(scatter)
    if keep:
        os.makedirs(keep, exist_ok=True)
        for folder in runs.values():
            dst = f"{keep}/{os.path.basename(folder)}"
            os.makedirs(dst, exist_ok=True)
            for f in ("summary.json", "cycles.csv"):
                if os.path.isfile(f"{folder}/{f}"):
                    shutil.copy(f"{folder}/{f}", dst)
        fields = []
        for r in rows:
            fields += [k for k in r if k not in fields]
        with open(f"{keep}/size_runs.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=fields, restval="")
            w.writeheader()
            w.writerows(rows)
        with open(f"{keep}/size_scatter.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(scatter[0].keys()))
            w.writeheader()
            w.writerows(scatter)


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2] if len(sys.argv) == 3 else None)
