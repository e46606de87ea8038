#!/usr/bin/env python3
"""check_lammps_curve.py: LAMMPS with bdem's law against bdem's own curve.

    check_lammps_curve.py LMP_BDEM WORKDIR NP REFERENCE_CURVE -- DECK_COMMAND ...

Runs DECK_COMMAND (it writes WORKDIR/sample.data and WORKDIR/in.uniaxial,
and may write REFERENCE_CURVE: bdem's run of the same set-up), runs the
deck with lmp_bdem under `mpirun -np NP`, and compares WORKDIR/curve.csv
with REFERENCE_CURVE. Fails (exit 1) when the initial modulus (10-40 % of
the peak, pre-peak) differs by more than 0.5 %, the peak by more than
1.5 %, the stress before 0.9 x the reference's strain at peak by more than
1 % of the peak, or, where both curves count broken bonds, the count at
the peak by more than 5 % (or 3 bonds). Before the peak the two codes
differ only in the order of the force sums (LAMMPS adds the ghosts' forces
across ranks); after it that difference grows, as in any softening run, so
it is not compared.

A cyclic curve (the reference's strain goes down somewhere) is compared
row by row at the same steps instead of at the same strain, up to the
reference's peak; the modulus is that of the first loading; and the
turning points (unloading and reloading) must come at the same steps
(within two rows) and strains (within 1 %).
"""
import csv
import os
import subprocess
import sys


def load(path):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith('#')))
    return [(float(r['strain']), float(r['stress']), float(r.get('broken') or 'nan'), int(r['step']))
            for r in rows]


def first_loading(curve):
    for k in range(1, len(curve)):
        if curve[k][0] < curve[k - 1][0]:
            return curve[:k]
    return curve


def turns(curve):
    """(step, strain) where the strain changes direction."""
    out = []
    for k in range(1, len(curve) - 1):
        d0, d1 = curve[k][0] - curve[k - 1][0], curve[k + 1][0] - curve[k][0]
        if d0 * d1 < 0 or (d0 != 0 and d1 == 0):
            out.append((curve[k][3], curve[k][0]))
    return out


def peak_of(curve):
    k = max(range(len(curve)), key=lambda i: curve[i][1])
    return curve[k]


def modulus(curve, peak):
    pts = []
    for e, s, *_ in curve:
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
            (e0, s0, *_), (e1, s1, *_) = curve[k - 1], curve[k]
            return s1 if e1 <= e0 else s0 + (s1 - s0) * (e - e0) / (e1 - e0)
    return None


def main():
    split = sys.argv.index('--')
    lmp, work, np, reference = sys.argv[1:split]
    os.makedirs(work, exist_ok=True)
    subprocess.run(sys.argv[split + 1:], check=True)
    subprocess.run(['mpirun', '--allow-run-as-root', '--oversubscribe', '-np', np, lmp,
                    '-in', 'in.uniaxial', '-log', 'none', '-screen', 'none'], cwd=work, check=True)
    ref, got = load(reference), load(os.path.join(work, 'curve.csv'))
    e_peak, peak, broken_ref, step_peak = peak_of(ref)
    _, got_peak, broken_got, _ = peak_of(got)
    cyclic = first_loading(ref) is not ref
    worst = 0.0
    if cyclic:
        by_step = {r[3]: r[1] for r in got}
        for e, s, _, step in ref:
            if step > step_peak:
                break
            if step in by_step:
                worst = max(worst, abs(by_step[step] - s) / peak)
    else:
        for e, s, *_ in ref:
            if e > 0.9 * e_peak:
                break
            v = at(got, e)
            if v is not None:
                worst = max(worst, abs(v - s) / peak)
    e_ref, e_got = modulus(first_loading(ref), peak), modulus(first_loading(got), got_peak)
    checks = [
        ('initial modulus', abs(e_got / e_ref - 1), 0.005),
        ('peak stress', abs(got_peak / peak - 1), 0.015),
        ('stress up to the peak, row by row / peak' if cyclic else 'stress before 0.9 strain at peak / peak',
         worst, 0.01),
    ]
    if cyclic:
        t_ref, t_got = turns(ref), turns(got)
        rows = ref[1][3] - ref[0][3]
        off = max([abs(a[0] - b[0]) / rows for a, b in zip(t_ref, t_got)], default=0)
        print(f"turning points: bdem {[(k, round(e, 6)) for k, e in t_ref]}, LAMMPS {[(k, round(e, 6)) for k, e in t_got]}")
        checks.append(('turning points, count apart', abs(len(t_ref) - len(t_got)), 0, 'count'))
        checks.append(('turning points, output rows apart', off, 2, 'rows'))
        checks.append(('turning points, strain', max([abs(b[1] / a[1] - 1) for a, b in zip(t_ref, t_got)], default=0),
                       0.01))
    if broken_ref == broken_ref and broken_got == broken_got:  # both counted (not NaN)
        checks.append(('broken bonds at the peak', abs(broken_got - broken_ref) / max(broken_ref, 60), 0.05))
    failed = False
    for name, value, bound, *unit in checks:
        ok = value <= bound
        failed |= not ok
        text = f"{value:g} (bound {bound:g})" if unit else f"{100 * value:.3f} % (bound {100 * bound:.1f} %)"
        print(f"{'ok  ' if ok else 'FAIL'} {name}: {text}")
    print(f"E0 {e_got / 1e9:.3f} GPa (bdem {e_ref / 1e9:.3f}), peak {got_peak / 1e6:.3f} MPa "
          f"(bdem {peak / 1e6:.3f}), broken at peak {broken_got:.0f} (bdem {broken_ref:.0f}), np {np}")
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
