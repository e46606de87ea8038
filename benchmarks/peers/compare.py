#!/usr/bin/env python3
"""compare.py: characteristics of curve.csv files written by bdem_cpm_compression
and yade_cpm_compression.py, their differences, and one picture of all curves.

    compare.py [--plot FILE.png] [--title T] LABEL=DIR|LABEL=CURVE.csv ...

The first run is the reference the others are compared with. For each run:
initial modulus (least-squares slope of stress on strain over the pre-peak
rows with 10 % .. 40 % of the peak stress: the same definition as
cpm_uniaxial.hpp's summarise()), peak stress, strain at peak, the largest
stress difference at equal step over the rows both have (relative to the
reference peak), and the timing.csv figures. Pure Python (no numpy); the
picture needs gnuplot.
"""
import argparse
import os
import subprocess
import sys


def read_csv(path):
    comments, header, rows = [], None, []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            if line.startswith('#'):
                comments.append(line[1:].strip())
                continue
            if header is None:
                header = line.split(',')
                continue
            rows.append({k: float(v) for k, v in zip(header, line.split(','))})
    return comments, rows


def summarise(rows):
    peak, at = 0.0, 0
    for k, r in enumerate(rows):
        if r['stress'] > peak:
            peak, at = r['stress'], k
    xs = [r['strain'] for r in rows[:at + 1] if 0.1 * peak <= r['stress'] <= 0.4 * peak]
    ys = [r['stress'] for r in rows[:at + 1] if 0.1 * peak <= r['stress'] <= 0.4 * peak]
    n = len(xs)
    modulus = 0.0
    if n >= 2:
        sx, sy = sum(xs), sum(ys)
        sxx, sxy = sum(x * x for x in xs), sum(x * y for x, y in zip(xs, ys))
        modulus = (n * sxy - sx * sy) / (n * sxx - sx * sx)
    return dict(modulus=modulus, points=n, peak=peak, strain_at_peak=rows[at]['strain'] if rows else 0.0)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--plot', help='write a PNG of the curves (gnuplot)')
    p.add_argument('--title', default='Uniaxial compression, CPM, same packing')
    p.add_argument('runs', nargs='+', help='LABEL=DIR')
    a = p.parse_args()
    runs = []
    for spec in a.runs:
        label, _, folder = spec.partition('=')
        if not folder:
            sys.exit('compare.py: expected LABEL=DIR, got ' + spec)
        # A run folder (curve.csv, timing.csv) or a curve file.
        cpath = folder if folder.endswith('.csv') else os.path.join(folder, 'curve.csv')
        comments, rows = read_csv(cpath)
        timing = None
        tpath = os.path.join(os.path.dirname(cpath), 'timing.csv') if not folder.endswith('.csv') else ''
        if os.path.exists(tpath):
            _, t = read_csv(tpath)
            timing = t[0] if t else None
        runs.append(dict(label=label, folder=folder, comments=comments, rows=rows, timing=timing,
                         summary=summarise(rows)))

    ref = runs[0]
    print('| run | E0 [GPa] | dE0 | peak [MPa] | dpeak | strain at peak [1e-3] | max |dstress| / ref peak | steps |')
    print('|---|---|---|---|---|---|---|---|')
    for r in runs:
        s, rs = r['summary'], ref['summary']
        by_step = {int(x['step']): x['stress'] for x in ref['rows']}
        common = [(by_step[int(x['step'])], x['stress']) for x in r['rows'] if int(x['step']) in by_step]
        dmax = max((abs(b - a_) for a_, b in common), default=0.0) / rs['peak'] if rs['peak'] else 0.0
        d = lambda k: '%+.2f %%' % (100 * (s[k] / rs[k] - 1)) if rs[k] else '-'
        print('| %s | %.3f | %s | %.3f | %s | %.4f | %.2f %% (%d rows) | %d |' % (
            r['label'], s['modulus'] / 1e9, d('modulus'), s['peak'] / 1e6, d('peak'), 1e3 * s['strain_at_peak'],
            100 * dmax, len(common), int(r['rows'][-1]['step']) if r['rows'] else 0))
    print()
    print('| run | threads | particles | interactions | steps | wall [s] | ns/step | ns/particle-step | '
          'ns/interaction-step | window ns/interaction-step | cpu [s] |')
    print('|---|---|---|---|---|---|---|---|---|---|---|')
    for r in runs:
        t = r['timing']
        if not t:
            continue
        print('| %s | %d | %d | %d | %d | %.3f | %.4g | %.4g | %.4g | %.4g | %.3f |' % (
            r['label'], t['threads'], t['particles'], t['interactions'], t['steps'], t['wall_s'], t['ns_per_step'],
            t['ns_per_particle_step'], t['ns_per_interaction_step'], t['window_ns_per_interaction_step'],
            t.get('cpu_s', 0.0)))

    if a.plot:
        data = []
        for r in runs:
            f = r['folder']
            path = os.path.abspath(f if f.endswith('.csv') else os.path.join(f, 'curve.csv'))
            data.append("'%s' using ($3*1e3):($4/1e6) with lines lw 2 title '%s'" % (path, r['label']))
        script = ("set terminal pngcairo size 1000,700 enhanced font 'DejaVu Sans,12'\n"
                  "set output '%s'\nset datafile separator ','\nset datafile commentschars '#'\n"
                  "set key bottom right autotitle columnhead\nset grid\nset xrange [0:*]\nset yrange [0:*]\nset xlabel 'axial strain [10^{-3}]'\n"
                  "set ylabel 'axial stress [MPa]'\nset title '%s'\nplot %s\n"
                  % (os.path.abspath(a.plot), a.title, ', \\\n     '.join(data)))
        subprocess.run(['gnuplot'], input=script.encode(), check=True)
        print('\nwrote ' + a.plot)


if __name__ == '__main__':
    main()
