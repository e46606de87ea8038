#!/usr/bin/env python3
"""Common points of repeated cycles (Karsan & Jirsa 1969).

Reads RUN/curve.csv of a cyclic run (segments: load 0, unload 1, reload 2,
unload 3, ...; Protocol::cyclic or Protocol::repeated, JSON protocol type
"repeated"). The common point of cycle k is where its reloading curve
(segment 2k) crosses the unloading curve it started from (segment 2k - 1),
in the stress-strain plane (both branches as polylines of the curve rows;
the last crossing along the reload: noise at the foot of the loop, where
the branches meet, may cross there too). Under cycles repeated to one strain
the common points fall from cycle to cycle towards the stability point
(Karsan & Jirsa: the lowest common point, the limit below which repeated
loading no longer accumulates strain); printed here: the lowest one found.

  scripts/common_points.py RUN [--f_c PA]

f_c: the monotonic strength for sigma/f_c (default: summary.json "f_c" of
RUN, i.e. the run's own peak stress). Prints, per cycle: the unloading point,
the common point (strain, stress, stress / sigma_un, stress / f_c); "none"
when the reload stays below the unloading branch up to the unloading point.
"""
import argparse
import csv
import json
import sys


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def crossing(p, q, r, s):
    """Intersection of segments p-q and r-s (points (x, y)), or None."""
    d = (q[0] - p[0]) * (s[1] - r[1]) - (q[1] - p[1]) * (s[0] - r[0])
    if d == 0:
        return None
    t = ((r[0] - p[0]) * (s[1] - r[1]) - (r[1] - p[1]) * (s[0] - r[0])) / d
    u = ((r[0] - p[0]) * (q[1] - p[1]) - (r[1] - p[1]) * (q[0] - p[0])) / d
    if 0 <= t <= 1 and 0 <= u <= 1:
        return (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]))
    return None


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run", help="run folder with curve.csv")
    ap.add_argument("--f_c", type=float, help="strength for sigma/f_c [Pa]")
    a = ap.parse_args(argv)
    rows = read_rows(f"{a.run}/curve.csv")
    seg = [int(float(r["segment"])) for r in rows]
    pts = [(float(r["strain"]), float(r["stress"])) for r in rows]
    f_c = a.f_c
    if f_c is None:
        try:
            f_c = float(json.load(open(f"{a.run}/summary.json"))["f_c"])
        except (OSError, KeyError, TypeError, ValueError):
            f_c = max(p[1] for p in pts)

    def branch(s):  # rows of segment s and the turning row after it
        idx = [k for k in range(len(rows)) if seg[k] == s]
        if idx and idx[-1] + 1 < len(rows):
            idx.append(idx[-1] + 1)
        return [pts[k] for k in idx]

    print("cycle,eps_un,sigma_un_MPa,common_strain,common_stress_MPa,common_over_sigma_un,common_over_f_c")
    lowest = None
    k = 1
    while True:
        unload, reload = branch(2 * k - 1), branch(2 * k)
        if len(unload) < 2 or len(reload) < 2:
            break
        # The unloading point: the first row of the unloading segment.
        eps_un, sig_un = unload[0]
        hit = None
        for m in range(1, len(reload)):
            for n in range(1, len(unload)):
                c = crossing(reload[m - 1], reload[m], unload[n - 1], unload[n])
                # (not the shared start of the two branches)
                if c is not None and c[0] > reload[0][0] + 1e-12:
                    hit = c  # (the last one along the reload)
        if hit:
            print(f"{k},{eps_un:.5e},{sig_un / 1e6:.3f},{hit[0]:.5e},{hit[1] / 1e6:.3f},"
                  f"{hit[1] / sig_un:.4f},{hit[1] / f_c:.4f}")
            if lowest is None or hit[1] < lowest[1][1]:
                lowest = (k, hit)
        else:
            print(f"{k},{eps_un:.5e},{sig_un / 1e6:.3f},none,none,none,none")
        k += 1
    if k == 1:
        sys.exit(f"{a.run}/curve.csv: no complete cycle (unload and reload segments)")
    print(f"# f_c {f_c / 1e6:.3f} MPa" + ("" if a.f_c else " (this run's largest stress: for cycles below the "
                                          "peak give the monotonic strength with --f_c)"))
    if lowest:
        print(f"# lowest common point (of cycles repeated to one strain: the stability point estimate): cycle {lowest[0]}, strain "
              f"{lowest[1][0]:.4e}, stress {lowest[1][1] / 1e6:.3f} MPa, sigma/f_c {lowest[1][1] / f_c:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
