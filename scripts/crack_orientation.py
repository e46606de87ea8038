#!/usr/bin/env python3
"""Crack orientations: the angle between each broken bond and the loading axis.

Reads RUN/crack_events.csv (columns nx, ny, nz: the unit vector from
particle i to particle j when the event was seen; for a broken bond, at the
first output row after the breakage). A bond that breaks opens a crack
whose plane is normal to the bond, so the angle theta between the bond and
the loading axis z, theta = acos(|nz|) in [0, 90] degrees, is also the angle
between the crack's normal and the axis: 0 = a crack across the axis (a
tensile crack of a direct tension test), 90 = a crack along the axis
(splitting under compression).

The histogram counts the broken bonds (events 'to' = 4) in bins of
90/BINS degrees. Bonds of an isotropic sample have directions spread
uniformly over the sphere: a fraction cos(a) - cos(b) of them lie in the
bin [a, b]; `ratio` is the bin's fraction over that isotropic fraction
(> 1: more cracks of that orientation than an isotropic sample's bonds
would give; the packing's own bond fabric is not removed).

  scripts/crack_orientation.py RUN [--bins N] [--pair K] [--cycle C] [--out FILE.csv]

--pair K keeps phase pair K only (the legend is in the file's comment line);
--cycle C keeps the breakages of cycle C only. Prints the histogram; writes
it to FILE.csv (default RUN/crack_orientation.csv) for
docs/plots/crack_orientation.gp:

  gnuplot -e "run='RUN'; png='cracks.png'" docs/plots/crack_orientation.gp
"""
import argparse
import csv
import math
import sys


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run", help="run folder with crack_events.csv")
    ap.add_argument("--bins", type=int, default=9, help="bins over 0-90 degrees (default 9)")
    ap.add_argument("--pair", type=int, help="phase pair index to keep")
    ap.add_argument("--cycle", type=int, help="cycle to keep")
    ap.add_argument("--out", help="CSV written for the plot (default RUN/crack_orientation.csv)")
    a = ap.parse_args(argv)
    if a.bins < 1:
        sys.exit("--bins: expected an integer >= 1")
    path = f"{a.run}/crack_events.csv"
    legend = ""
    with open(path) as f:
        lines = []
        for line in f:
            if line.startswith("#"):
                legend = legend or line[1:].strip()
            else:
                lines.append(line)
    rows = list(csv.DictReader(lines))
    if rows and "nz" not in rows[0]:
        sys.exit(f"{path}: no nx, ny, nz columns (written by an older bdem: rerun the test)")
    angles, missing = [], 0
    for r in rows:
        if int(r["to"]) != 4:
            continue
        if a.pair is not None and int(r["phase_pair"]) != a.pair:
            continue
        if a.cycle is not None and int(r["cycle"]) != a.cycle:
            continue
        n = [float(r["nx"]), float(r["ny"]), float(r["nz"])]
        length = math.sqrt(sum(c * c for c in n))
        if length == 0:
            missing += 1
            continue
        angles.append(math.degrees(math.acos(min(1.0, abs(n[2]) / length))))
    if not angles:
        sys.exit(f"{path}: no broken bonds with a direction" + (f" ({missing} without)" if missing else ""))
    width = 90.0 / a.bins
    counts = [0] * a.bins
    for t in angles:
        counts[min(a.bins - 1, int(t / width))] += 1
    total = len(angles)
    out = a.out or f"{a.run}/crack_orientation.csv"
    header = "angle_from_deg,angle_to_deg,angle_mid_deg,count,fraction,isotropic_fraction,ratio"
    print(f"# {legend}" if legend else "# (no legend line)")
    print(f"# {total} broken bonds" + (f", phase pair {a.pair}" if a.pair is not None else "") +
          (f", cycle {a.cycle}" if a.cycle is not None else "") +
          (f"; {missing} without a direction left out" if missing else ""))
    print(header)
    with open(out, "w") as f:
        f.write(header + "\n")
        for b in range(a.bins):
            lo, hi = b * width, (b + 1) * width
            iso = math.cos(math.radians(lo)) - math.cos(math.radians(hi))
            frac = counts[b] / total
            line = f"{lo:.1f},{hi:.1f},{lo + width / 2:.1f},{counts[b]},{frac:.4f},{iso:.4f},{frac / iso:.3f}"
            print(line)
            f.write(line + "\n")
    mean = sum(angles) / total
    # An isotropic set of directions has a mean angle of 1 radian (57.3 degrees).
    print(f"# mean angle {mean:.1f} deg (isotropic: 57.3); "
          f"below 30 deg {sum(t < 30 for t in angles) / total:.3f} (isotropic 0.134), "
          f"above 60 deg {sum(t > 60 for t in angles) / total:.3f} (isotropic 0.500)")
    print(f"# written: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
