#!/usr/bin/env python3
"""timing_table.py: the throughput table of docs/PEERS.md from timing.csv files.

    timing_table.py LABEL=GLOB [LABEL=GLOB ...]

Each GLOB matches run folders (e.g. 'out/t5k/bdem-j1-r*'); the repeats of a
label are summarised by their minimum and median. Columns: wall time per
step, per particle-step and per interaction-step over the whole timed loop,
per interaction-step over the elastic window (steps 200-1200), and process
CPU time per interaction-step (all threads; less sensitive to other jobs on
the machine than the wall time).
"""
import glob
import os
import statistics
import sys


def read_timing(path):
    lines = [l.strip() for l in open(path) if l.strip() and not l.startswith('#')]
    return dict(zip(lines[0].split(','), map(float, lines[1].split(','))))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print('| run | repeats | particles | interactions | steps | ns/step | ns/particle-step | '
          'ns/interaction-step | window ns/interaction-step | CPU ns/interaction-step |')
    print('|---|---|---|---|---|---|---|---|---|---|')
    for spec in sys.argv[1:]:
        label, _, pattern = spec.partition('=')
        runs = [read_timing(os.path.join(d, 'timing.csv')) for d in sorted(glob.glob(pattern))
                if os.path.exists(os.path.join(d, 'timing.csv'))]
        if not runs:
            print('| %s | 0 | | | | | | | | |' % label)
            continue

        def cell(key, fmt='%.3g', f=lambda t, k: t[k]):
            v = [f(t, key) for t in runs]
            if len(v) == 1:
                return fmt % v[0]
            return (fmt + ' (median ' + fmt + ')') % (min(v), statistics.median(v))

        cpu = lambda t, k: 1e9 * t['cpu_s'] / (t['steps'] * t['interactions'])
        print('| %s | %d | %d | %d | %d | %s | %s | %s | %s | %s |' % (
            label, len(runs), runs[0]['particles'], runs[0]['interactions'], runs[0]['steps'],
            cell('ns_per_step', '%.4g'), cell('ns_per_particle_step', '%.4g'),
            cell('ns_per_interaction_step', '%.4g'), cell('window_ns_per_interaction_step', '%.4g'),
            cell('cpu', '%.4g', cpu)))


if __name__ == '__main__':
    main()
