#!/usr/bin/env python3
"""Envelope of a cyclic compression curve against the monotonic curve.

The envelope is the cyclic curve where the strain exceeds every earlier
strain (the virgin loading); both curves are interpolated on a grid of
eps_c / 20 up to 2 eps_c and compared (issue bound: 10 %).

  scripts/compare_envelope.py MONOTONIC_DIR CYCLIC_DIR [EPS_C]

EPS_C defaults to the monotonic run's summary.json value.
"""
import csv
import json
import sys


def curve(folder):
    with open(f"{folder}/curve.csv") as f:
        rows = list(csv.DictReader(row for row in f if not row.startswith("#")))
    return [float(r["strain"]) for r in rows], [float(r["stress"]) for r in rows]


def interpolate(e, s, x):
    for i in range(1, len(e)):
        if e[i - 1] <= x <= e[i]:
            t = (x - e[i - 1]) / (e[i] - e[i - 1]) if e[i] > e[i - 1] else 0.0
            return s[i - 1] + t * (s[i] - s[i - 1])
    return None


def envelope(e, s):
    """The virgin-loading part of a cyclic curve (strain beyond every earlier strain)."""
    env_e, env_s, top = [], [], float("-inf")
    for x, y in zip(e, s):
        if x > top:
            env_e.append(x)
            env_s.append(y)
            top = x
    return env_e, env_s


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    mono, cyc = sys.argv[1], sys.argv[2]
    eps_c = float(sys.argv[3]) if len(sys.argv) > 3 else json.load(open(f"{mono}/summary.json"))["eps_c"]
    em, sm = curve(mono)
    ec, sc = curve(cyc)
    env_e, env_s = envelope(ec, sc)
    worst = (0.0, 0.0)
    print("eps/eps_c,cyclic_envelope_MPa,monotonic_MPa,difference_percent")
    for k in range(1, 41):
        x = k / 20 * eps_c
        a, b = interpolate(env_e, env_s, x), interpolate(em, sm, x)
        if a is None or b is None or b == 0:
            continue
        d = (a - b) / b
        if abs(d) > abs(worst[0]):
            worst = (d, x)
        print(f"{x / eps_c:.2f},{a / 1e6:.2f},{b / 1e6:.2f},{100 * d:+.1f}")
    print(f"# largest deviation up to 2 eps_c: {100 * worst[0]:+.1f} % at eps/eps_c {worst[1] / eps_c:.2f}")
    return 0 if abs(worst[0]) <= 0.10 else 1


if __name__ == "__main__":
    sys.exit(main())
