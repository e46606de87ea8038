#!/usr/bin/env python3
"""check_lammps_restart.py: bdem's bond history survives a LAMMPS restart.

    check_lammps_restart.py LMP_BDEM WORKDIR -- DECK_COMMAND ...

DECK_COMMAND writes WORKDIR/in.uniaxial (lammps_cpm_deck). The deck runs
once straight through on 2 ranks, and once cut in two: the first half on 2
ranks ending in write_restart, the second read back on 3 ranks (so every
atom's record of fix bdem/bond_state and the bond style's coefficients come
from the restart file and go to other ranks). Fails (exit 1) when the
stress of the last rows differs by more than 0.1 % (the split run rebuilds
its neighbour lists, which reorders the force sums), or when the split
run's stress falls away (a bond history lost at the restart would restart
every bond from zero strain).
"""
import csv
import os
import subprocess
import sys


def rows(path):
    with open(path) as f:
        return {int(r['step']): float(r['stress']) for r in csv.DictReader(f)}


def main():
    split = sys.argv.index('--')
    lmp, work = sys.argv[1:split]
    os.makedirs(work, exist_ok=True)
    subprocess.run(sys.argv[split + 1:], check=True)
    deck = open(os.path.join(work, 'in.uniaxial')).read().splitlines()
    total = int(next(l for l in reversed(deck) if l.startswith('run ')).split()[1])
    half = total // 2
    first = []
    for line in deck:
        if line == f'run {total}':
            first += [f'run {half}', 'write_restart state.restart']
        else:
            first.append(line.replace('file curve.csv', 'file curve_a.csv'))
    again = ['units si', 'atom_style hybrid sphere bond', 'atom_modify map array', 'read_restart state.restart']
    again += [l.replace('file curve.csv', 'file curve_b.csv') for l in deck
              if l.startswith(('comm_modify', 'neighbor', 'fix ', 'compute ', 'variable ', 'thermo'))
              and not l.startswith('variable vz')]
    again.append(f'run {total - half}')
    for name, text in (('in.first', first), ('in.again', again)):
        with open(os.path.join(work, name), 'w') as f:
            f.write('\n'.join(text) + '\n')
    mpirun = ['mpirun', '--allow-run-as-root', '--oversubscribe']
    for np, deck_file in (('2', 'in.uniaxial'), ('2', 'in.first'), ('3', 'in.again')):
        subprocess.run(mpirun + ['-np', np, lmp, '-in', deck_file, '-log', 'none', '-screen', 'none'],
                       cwd=work, check=True)
    straight, resumed = rows(os.path.join(work, 'curve.csv')), rows(os.path.join(work, 'curve_b.csv'))
    common = sorted(set(straight) & set(resumed))[-5:]
    worst = max(abs(resumed[s] / straight[s] - 1) for s in common)
    ok = len(common) == 5 and worst <= 1e-3
    print(f"{'ok  ' if ok else 'FAIL'} stress after the restart, last {len(common)} rows: "
          f"{100 * worst:.4f} % (bound 0.1 %); step {common[-1]}: {resumed[common[-1]] / 1e6:.4f} MPa "
          f"(straight {straight[common[-1]] / 1e6:.4f})")
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
