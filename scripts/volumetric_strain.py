#!/usr/bin/env python3
"""Lateral and volumetric strain against axial strain; the volumetric reversal.

Reads RUN/curve.csv of a compression run (monotonic or cyclic). The rig
writes, compression positive, the axial strain `strain` and the lateral
strain `lateral_strain` (mean radial displacement over mean radius of the
mantle particles near mid-height, positive: expansion). Here, in the same
compression-positive convention,

    eps_lat = -lateral_strain              (negative when the sample expands)
    eps_v   = eps_axial + 2 eps_lat        (positive: the volume decreases)

The volumetric reversal point (onset of unstable cracking, Richart et al.
1928, Kupfer et al. 1969; about 0.75-0.9 f_c before the peak in tests) is
the maximum of eps_v on the virgin loading curve (the rows whose axial
strain exceeds every earlier one, before and after the peak): there eps_v
stops growing in compression. It is reported with sigma/f_c and the branch
it lies on (a reversal after the peak: the model dilates too late). eps_v
is smoothed by a centred running mean over WINDOW rows (default 9) before
the maximum is taken; f_c is the peak stress of the run.

  scripts/volumetric_strain.py RUN [--window N] [--out FILE.csv]

Prints the reversal point (strain, stress, sigma/f_c, eps_v) and the curve
it plots (every row of the virgin loading); writes it to FILE.csv (default
RUN/volumetric.csv: axial, lateral, volumetric strain, stress; the last
line is a comment with the reversal point) and the reversal point alone to
FILE_reversal.csv (RUN/volumetric_reversal.csv) for docs/plots/volumetric.gp:

  gnuplot -e "run='RUN'; png='volumetric.png'" docs/plots/volumetric.gp
"""
import argparse
import csv
import sys


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def running_mean(values, window):
    half = max(0, window // 2)
    out = []
    for k in range(len(values)):
        lo, hi = max(0, k - half), min(len(values), k + half + 1)
        out.append(sum(values[lo:hi]) / (hi - lo))
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run", help="run folder with curve.csv")
    ap.add_argument("--window", type=int, default=9, help="rows of the running mean of eps_v (default 9)")
    ap.add_argument("--out", help="CSV written for the plot (default RUN/volumetric.csv)")
    a = ap.parse_args(argv)
    rows = read_rows(f"{a.run}/curve.csv")
    if not rows or "lateral_strain" not in rows[0]:
        sys.exit(f"{a.run}/curve.csv: no rows or no lateral_strain column")
    axial = [float(r["strain"]) for r in rows]
    lateral = [-float(r["lateral_strain"]) for r in rows]  # compression positive
    stress = [float(r["stress"]) for r in rows]
    f_c = max(stress)
    if not f_c > 0:
        sys.exit(f"{a.run}/curve.csv: no compressive stress (a tension test?)")
    peak = stress.index(f_c)
    # The virgin loading up to the peak: rows past every earlier axial strain.
    virgin, top = [], float("-inf")
    for k in range(peak + 1):
        if axial[k] > top:
            virgin.append(k)
            top = axial[k]
    # ... and on past the peak (plotted, not searched for the reversal).
    after = []
    for k in range(peak + 1, len(rows)):
        if axial[k] > top:
            after.append(k)
            top = axial[k]
    curve = virgin + after
    eps_v = [axial[k] + 2 * lateral[k] for k in curve]
    smooth = running_mean(eps_v, a.window)
    best = max(range(len(curve)), key=lambda m: smooth[m])
    k = curve[best]
    branch = "ascending branch, before the peak" if k < peak else (
        "at the peak" if k == peak else "descending branch, after the peak")
    at_end = best >= len(curve) - max(1, a.window // 2)
    out = a.out or f"{a.run}/volumetric.csv"
    print("axial_strain,lateral_strain,volumetric_strain,volumetric_smoothed,stress_MPa,stress_over_f_c")
    with open(out, "w") as f:
        f.write("axial_strain,lateral_strain,volumetric_strain,volumetric_smoothed,stress_MPa,stress_over_f_c\n")
        for m, q in enumerate(curve):
            line = (f"{axial[q]:.6e},{lateral[q]:.6e},{eps_v[m]:.6e},{smooth[m]:.6e},"
                    f"{stress[q] / 1e6:.4f},{stress[q] / f_c:.4f}")
            print(line)
            f.write(line + "\n")
        f.write(f"# reversal: axial_strain {axial[k]:.6e} stress_MPa {stress[k] / 1e6:.4f} "
                f"stress_over_f_c {stress[k] / f_c:.4f} volumetric_strain {smooth[best]:.6e}\n")
    print(f"# f_c {f_c / 1e6:.3f} MPa at axial strain {axial[peak]:.4e} (lateral strain: mid-height mantle)")
    print(f"# volumetric reversal: axial strain {axial[k]:.4e} ({axial[k] / axial[peak]:.3f} eps_c), "
          f"stress {stress[k] / 1e6:.3f} MPa, sigma/f_c {stress[k] / f_c:.3f} on the {branch}, "
          f"eps_v {smooth[best]:.4e} (running mean of {a.window} rows)")
    if at_end:
        print("# note: eps_v still grows at the end of the curve: no reversal found")
    rev = (out[:-4] if out.endswith(".csv") else out) + "_reversal.csv"
    with open(rev, "w") as f:
        f.write("axial_strain,stress_MPa,stress_over_f_c,volumetric_strain,lateral_strain\n")
        f.write(f"{axial[k]:.6e},{stress[k] / 1e6:.4f},{stress[k] / f_c:.4f},{smooth[best]:.6e},{lateral[k]:.6e}\n")
    print(f"# written: {out}, {rev}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
