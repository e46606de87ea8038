#!/usr/bin/env python3
"""check_cpm_curve.py: LAMMPS with bdem's CPM law against bdem's own curve.

    check_cpm_curve.py DECK_TOOL LMP_BDEM PACKING REFERENCE_CURVE WORKDIR NP

Writes the YADE-style uniaxial set-up of PACKING as a LAMMPS input
(lammps_cpm_deck), runs it with lmp_bdem under `mpirun -np NP`, and compares
the curve with REFERENCE_CURVE (bdem_cpm_compression's curve.csv of the same
set-up, which test_cpm_reference_curve keeps equal to bdem's engine). Fails
(exit 1) when the initial modulus differs by more than 0.5 %, the peak by
more than 1.5 %, or the stress before 0.9 x the reference's strain at peak
by more than 1 % of the peak. Before the peak the two codes differ only in
the order of the force sums (LAMMPS adds ghost forces across ranks); after
it that difference grows, as in any softening run, so it is not compared.
"""
import csv
import os
import subprocess
import sys


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith('#')))
    return [(float(r['strain']), float(r['stress'])) for r in rows]


def modulus(curve, peak):
    pts = []
    for e, s in curve:
        if s >= peak:
            break
        if 0.1 * peak <= s <= 0.4 * peak:
            pts.append((e, s))
    n = len(pts)
    sx = sum(e for e, _ in pts); sy = sum(s for _, s in pts)
    sxx = sum(e * e for e, _ in pts); sxy = sum(e * s for e, s in pts)
    return (n * sxy - sx * sy) / (n * sxx - sx * sx)


def at(curve, e):
    for k in range(1, len(curve)):
        if curve[k][0] >= e:
            (e0, s0), (e1, s1) = curve[k - 1], curve[k]
            return s1 if e1 <= e0 else s0 + (s1 - s0) * (e - e0) / (e1 - e0)
    return None


def main():
    tool, lmp, packing, reference, work, np = sys.argv[1:7]
    ref = load(reference)
    peak = max(s for _, s in ref)
    strain_at_peak = next(e for e, s in ref if s == peak)
    os.makedirs(work, exist_ok=True)
    subprocess.run([tool, '--packing', packing, '--out', work, '--strain-rate', '2.5',
                    '--max-strain', str(1.2 * strain_at_peak)], check=True)
    subprocess.run(['mpirun', '--allow-run-as-root', '--oversubscribe', '-np', np, lmp,
                    '-in', 'in.uniaxial', '-log', 'none', '-screen', 'none'], cwd=work, check=True)
    got = load(os.path.join(work, 'curve.csv'))
    got_peak = max(s for _, s in got)
    worst = 0.0
    for e, s in ref:
        if e > 0.9 * strain_at_peak:
            break
        v = at(got, e)
        if v is not None:
            worst = max(worst, abs(v - s) / peak)
    e_ref, e_got = modulus(ref, peak), modulus(got, got_peak)
    checks = [
        ('initial modulus', abs(e_got / e_ref - 1), 0.005),
        ('peak stress', abs(got_peak / peak - 1), 0.015),
        ('stress before 0.9 strain at peak / peak', worst, 0.01),
    ]
    failed = False
    for name, value, bound in checks:
        ok = value <= bound
        failed |= not ok
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {100 * value:.3f} % (bound {100 * bound:.1f} %)")
    print(f"E0 {e_got / 1e9:.3f} GPa (bdem {e_ref / 1e9:.3f}), peak {got_peak / 1e6:.3f} MPa "
          f"(bdem {peak / 1e6:.3f}), np {np}")
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
