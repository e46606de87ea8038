# yade_cpm_compression.py: the YADE half of the bdem/YADE comparison
# (docs/PEERS.md). Runs in the Debian `yade` binary (2023.02a), headless:
#
#   yade -n -j1 -x benchmarks/peers/yade_cpm_compression.py --packing FILE --out DIR [options]
#
# It reads a bdem packing file (x y z r phase per line, '#' header lines;
# ymport.text reads the first four columns), gives every sphere one CpmMat
# with the parameters of bdem's CPM-equivalent law (laws/cpm_bond.hpp uses
# YADE's names and uniax.py's defaults), bonds every pair with
# |d| <= (1 + gamma)(r1 + r2) at the first step (interactionDetectionFactor =
# aabbEnlargeFactor = 1 + gamma, both reset to 1 after it, as uniax.py does)
# and compresses it with UniaxialStrainer (axis z, symmetric, setSpeeds,
# end particles within 2.2 r of either end face, free laterally and in
# rotation) at the given strain rate, with NewtonIntegrator's local damping
# and a forced time step. It writes DIR/curve.csv and DIR/timing.csv with
# the columns bdem_cpm_compression writes (compression positive).
#
# Options (defaults: uniax.py's):
#   --packing FILE        bdem packing file (required)
#   --out DIR             output folder (out-yade)
#   --dt S                time step; 0: 0.8 PWaveTimeStep (uniax.py)
#   --strain-rate R       compression positive [1/s] (0.5)
#   --damping D           NewtonIntegrator damping (0.4)
#   --output-every N      curve row interval [steps] (20)
#   --max-steps N         stop after N steps (0: none)
#   --max-strain E        stop at this strain (5e-3)
#   --stop-ratio R        stop past the peak once stress < R peak (0.5)
#   --young --poisson --sigmaT --tanFrictionAngle --epsCrackOnset --relDuctility --density
#   --gamma G             interaction range: interactionDetectionFactor = 1 + G (0.5)
#   --avoid-granular-ratcheting 0|1
#                         Ig2_Sphere_Sphere_ScGeom.avoidGranularRatcheting (YADE's default 1;
#                         0 gives the kinematics bdem uses, see docs/PEERS.md)
#   --count-damaged 0|1   count bonds with omega > 0 at each row (1; costs Python time
#                         outside the timed loop)
#   --note TEXT           a comment line for the outputs
import argparse
import math
import os
import resource
import sys
import time

import yade
from yade import O, ymport
from yade.wrapper import (CpmMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb,
                          InteractionLoop, Ig2_Sphere_Sphere_ScGeom, Ip2_CpmMat_CpmMat_CpmPhys,
                          Law2_ScGeom_CpmPhys_Cpm, NewtonIntegrator, UniaxialStrainer)
from yade.utils import PWaveTimeStep

p = argparse.ArgumentParser(prog='yade_cpm_compression.py')
p.add_argument('--packing', required=True)
p.add_argument('--out', default='out-yade')
p.add_argument('--dt', type=float, default=0.0)
p.add_argument('--strain-rate', type=float, default=0.5)
p.add_argument('--damping', type=float, default=0.4)
p.add_argument('--output-every', type=int, default=20)
p.add_argument('--max-steps', type=int, default=0)
p.add_argument('--max-strain', type=float, default=5e-3)
p.add_argument('--stop-ratio', type=float, default=0.5)
p.add_argument('--young', type=float, default=24e9)
p.add_argument('--poisson', type=float, default=0.2)
p.add_argument('--sigmaT', type=float, default=3.5e6)
p.add_argument('--tanFrictionAngle', type=float, default=0.8)
p.add_argument('--epsCrackOnset', type=float, default=1e-4)
p.add_argument('--relDuctility', type=float, default=30.0)
p.add_argument('--density', type=float, default=4800.0)
p.add_argument('--gamma', type=float, default=0.5)
p.add_argument('--boundary-factor', type=float, default=2.2)
p.add_argument('--avoid-granular-ratcheting', type=int, default=1, choices=(0, 1))
p.add_argument('--count-damaged', type=int, default=1, choices=(0, 1))
p.add_argument('--note', default='')
a = p.parse_args(sys.argv[1:])


def g(v):
    """A real as bdem's CSV writer writes it (10 significant digits)."""
    return format(v, '.10g')


def g17(v):
    return format(v, '.17g')


# --- the sample -----------------------------------------------------------------
mat = O.materials.append(CpmMat(young=a.young, poisson=a.poisson, sigmaT=a.sigmaT,
                                frictionAngle=math.atan(a.tanFrictionAngle),
                                epsCrackOnset=a.epsCrackOnset, relDuctility=a.relDuctility,
                                damLaw=1, density=a.density))
ids = O.bodies.append(ymport.text(a.packing, material=mat))
assert ids == list(range(len(ids))), 'bodies must have the ids of their file lines'
n = len(ids)
diameter = None
with open(a.packing) as f:
    for line in f:
        if line.startswith('# domain:'):
            t = line.split()
            if t[2] == 'cylinder':
                diameter = float(t[t.index('diameter') + 1])
            break
if diameter is None:
    sys.exit('yade_cpm_compression.py: the packing must be a cylinder (# domain: cylinder diameter D ...)')
area = math.pi * 0.25 * diameter * diameter

# The strained ends: utils.negPosExtremeIds(axis=2, distFactor=2.2) over all spheres.
zmin = min(O.bodies[i].state.pos[2] - O.bodies[i].shape.radius for i in ids)
zmax = max(O.bodies[i].state.pos[2] + O.bodies[i].shape.radius for i in ids)
bottom = [i for i in ids if O.bodies[i].state.pos[2] - O.bodies[i].shape.radius * a.boundary_factor <= zmin]
top = [i for i in ids if O.bodies[i].state.pos[2] + O.bodies[i].shape.radius * a.boundary_factor >= zmax]
length0 = O.bodies[top[0]].state.pos[2] - O.bodies[bottom[0]].state.pos[2]

factor = 1.0 + a.gamma
is2aabb = Bo1_Sphere_Aabb(aabbEnlargeFactor=factor)
ss2sc = Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=factor,
                                 avoidGranularRatcheting=bool(a.avoid_granular_ratcheting))
O.engines = [
    ForceResetter(),
    InsertionSortCollider([is2aabb]),
    InteractionLoop(
        [ss2sc],
        [Ip2_CpmMat_CpmMat_CpmPhys()],
        [Law2_ScGeom_CpmPhys_Cpm()]),
    NewtonIntegrator(damping=a.damping, label='newton'),
    UniaxialStrainer(strainRate=-a.strain_rate, axis=2, asymmetry=0, posIds=top, negIds=bottom,
                     crossSectionArea=area, blockDisplacements=False, blockRotations=False,
                     setSpeeds=True, label='strainer'),
]
dt_pwave = PWaveTimeStep()
O.dt = a.dt if a.dt > 0 else 0.8 * dt_pwave

# The bonding step (at rest), then the interaction range back to contact.
O.step()
ss2sc.interactionDetectionFactor = 1.0
is2aabb.aabbEnlargeFactor = 1.0
bonds0 = O.interactions.countReal()
print('yade: %d particles, %d bonds (factor %g), ends %d bottom + %d top (reference #%d, #%d), '
      'L0 %.6g m, A %.6g m^2' % (n, bonds0, factor, len(bottom), len(top), bottom[0], top[0], length0, area))
print('yade: dt %.6g s (0.8 PWaveTimeStep %.6g), strain rate %g /s, damping %g, %d thread(s), '
      'avoidGranularRatcheting %d' % (O.dt, 0.8 * dt_pwave, a.strain_rate, a.damping, O.numThreads,
                                      a.avoid_granular_ratcheting))
sys.stdout.flush()

# --- the loading loop -----------------------------------------------------------
rows = []
wall = 0.0
cpu = 0.0
interaction_steps = 0.0


def cpu_seconds():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def record():
    dt = O.dt if O.iter > 1 else 0.0  # the ends start to move after the first step
    ftop = sum(O.forces.f(i)[2] for i in top)
    fbottom = sum(O.forces.f(i)[2] for i in bottom)
    bt, bb = O.bodies[top[0]].state, O.bodies[bottom[0]].state
    # The positions the forces were computed at (NewtonIntegrator has moved
    # them since, at the axial speed the strainer keeps constant).
    length = (bt.pos[2] - bt.vel[2] * dt) - (bb.pos[2] - bb.vel[2] * dt)
    real = damaged = contacts = 0
    if a.count_damaged:
        for i in O.interactions:
            if not i.isReal:
                continue
            real += 1
            if not i.phys.isCohesive:
                contacts += 1
            elif i.phys.omega > 0:
                damaged += 1
    else:
        real = O.interactions.countReal()
    st, sb = ftop / area, -fbottom / area
    rows.append(dict(step=O.iter, time=O.time, strain=-(length / length0 - 1), stress=0.5 * (st + sb),
                     stress_top=st, stress_bottom=sb, bonds=real - contacts, damaged_bonds=damaged,
                     contacts=contacts, wall_s=wall))


record()
peak, strain_at_peak, stopped_after_peak = 0.0, 0.0, False
while True:
    k = a.output_every - (O.iter % a.output_every)
    if a.max_steps > 0:
        k = min(k, a.max_steps - O.iter)
    if k <= 0:
        break
    real = O.interactions.countReal()
    t0, c0 = time.perf_counter(), cpu_seconds()
    O.run(k, True)
    wall += time.perf_counter() - t0
    cpu += cpu_seconds() - c0
    interaction_steps += k * real
    record()
    r = rows[-1]
    if r['stress'] > peak:
        peak, strain_at_peak = r['stress'], r['strain']
    if r['strain'] > strain_at_peak and r['stress'] < a.stop_ratio * peak:
        stopped_after_peak = True
        break
    if r['strain'] >= a.max_strain or (a.max_steps > 0 and O.iter >= a.max_steps):
        break

# --- outputs --------------------------------------------------------------------
os.makedirs(a.out, exist_ok=True)
comments = [
    'code: yade %s (Debian package; benchmarks/peers/yade_cpm_compression.py, avoidGranularRatcheting %d)'
    % (yade.config.version, a.avoid_granular_ratcheting),
    'packing: ' + a.packing,
    'particles %d bonds %d ends %d %d L0 %s area %s' % (n, bonds0, len(bottom), len(top), g17(length0), g17(area)),
    'dt %s strain_rate %s damping %s threads %d' % (g17(O.dt), g17(a.strain_rate), g17(a.damping), O.numThreads),
    'CpmMat young %s poisson %s sigmaT %s tanFrictionAngle %s epsCrackOnset %s relDuctility %s density %s gamma %s'
    % tuple(g17(v) for v in (a.young, a.poisson, a.sigmaT, a.tanFrictionAngle, a.epsCrackOnset,
                             a.relDuctility, a.density, a.gamma)),
    'compression positive; stress = (top - bottom axial end forces) / (2 area); wall_s: loading loop',
]
if a.note:
    comments.append('note: ' + a.note)
columns = ['step', 'time', 'strain', 'stress', 'stress_top', 'stress_bottom', 'bonds', 'damaged_bonds',
           'contacts', 'wall_s']
integer = {'step', 'bonds', 'damaged_bonds', 'contacts'}
with open(os.path.join(a.out, 'curve.csv'), 'w') as f:
    for c in comments:
        f.write('# ' + c + '\n')
    f.write(','.join(columns) + '\n')
    for r in rows:
        f.write(','.join(str(int(r[c])) if c in integer else g(r[c]) for c in columns) + '\n')

timed = O.iter - 1
inter = interaction_steps / timed
w = {}
for r in rows:
    for edge in (200, 1200):
        if edge not in w and r['step'] >= edge:
            w[edge] = (r['step'], r['wall_s'])
s0, w0 = w.get(200, (0, 0.0))
s1, w1 = w.get(1200, (0, 0.0))
window_ns = 1e9 * (w1 - w0) / ((s1 - s0) * inter) if s1 > s0 else 0.0
with open(os.path.join(a.out, 'timing.csv'), 'w') as f:
    for c in comments:
        f.write('# ' + c + '\n')
    f.write('threads,particles,interactions,steps,wall_s,ns_per_step,ns_per_particle_step,'
            'ns_per_interaction_step,window_first,window_last,window_wall_s,window_ns_per_interaction_step,'
            'cpu_s\n')
    f.write(','.join([str(O.numThreads), str(n), g(inter), str(timed), g(wall), g(1e9 * wall / timed),
                      g(1e9 * wall / (timed * n)), g(1e9 * wall / interaction_steps), str(s0), str(s1),
                      g(w1 - w0 if s1 > s0 else 0.0), g(window_ns), g(cpu)]) + '\n')

print('yade: %d steps in %.3f s (cpu %.3f s): %.4g ns/step, %.4g ns/particle-step, %.4g ns/interaction-step '
      '(window %d-%d: %.4g ns/interaction-step)' % (O.iter, wall, cpu, 1e9 * wall / timed, 1e9 * wall / (timed * n),
                                                    1e9 * wall / interaction_steps, s0, s1, window_ns))
print('yade: peak %.5g MPa at strain %.5g%s' % (peak / 1e6, strain_at_peak,
                                                '' if stopped_after_peak else ' (stopped before the post-peak drop)'))
sys.stdout.flush()
