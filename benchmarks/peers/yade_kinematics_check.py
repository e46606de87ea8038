# yade_kinematics_check.py: what YADE's ScGeom makes of a tangential motion of
# a distant (bonded) CPM pair, with avoidGranularRatcheting on (YADE's
# default) and off. Measures docs/PEERS.md's kinematics difference:
#
#   yade -n -j1 -x benchmarks/peers/yade_kinematics_check.py
#
# Two spheres r = 1 mm, centre distance d = 1.4 (r1 + r2) (bonded with
# interactionDetectionFactor 1.5), all DOFs blocked; sphere 2 is given
# (a) a tangential velocity v, (b) a spin w about an axis normal to the bond,
# for N steps. Printed: the shear strain |epsT| YADE accumulates, against
#   (a) v N dt / L0                      (the relative displacement / L0, bdem)
#   (b) w N dt (d / 2) / L0              (spin x arm to the contact point, bdem)
# and the ratios, which are (r1 + r2) / d and r2 / (d / 2) = (r1 + r2) / d for
# equal radii when avoidGranularRatcheting is on.
import math
import sys

from yade import O
from yade.wrapper import (CpmMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, InteractionLoop,
                          Ig2_Sphere_Sphere_ScGeom, Ip2_CpmMat_CpmMat_CpmPhys, Law2_ScGeom_CpmPhys_Cpm,
                          NewtonIntegrator)
from yade import utils

r = 1e-3
d = 1.4 * 2 * r
steps, dt = 100, 1e-7


def run(agr, motion):
    O.reset()
    mat = O.materials.append(CpmMat(young=24e9, poisson=0.2, sigmaT=3.5e6, frictionAngle=math.atan(0.8),
                                    epsCrackOnset=1e-4, relDuctility=30, density=4800))
    b1 = O.bodies.append(utils.sphere((0, 0, 0), r, material=mat, fixed=True))
    b2 = O.bodies.append(utils.sphere((d, 0, 0), r, material=mat, fixed=True))
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.5)]),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=1.5, avoidGranularRatcheting=agr)],
                        [Ip2_CpmMat_CpmMat_CpmPhys()], [Law2_ScGeom_CpmPhys_Cpm()]),
        NewtonIntegrator(damping=0),
    ]
    O.dt = dt
    O.step()
    assert O.interactions.countReal() == 1
    v, w = 1e-3, 1.0
    if motion == 'translation':
        O.bodies[b2].state.vel = (0, v, 0)
        expected = v * steps * dt / d
    else:
        O.bodies[b2].state.angVel = (0, 0, w)
        expected = w * steps * dt * (d / 2) / d
    O.run(steps, True)
    i = O.interactions[b1, b2]
    # Relative to the first (rest) step the pair moved for `steps` steps; the
    # displacement of the last step is accumulated in that step's epsT.
    got = i.phys.epsT.norm()
    return got, expected


print('YADE kinematics of a distant pair, d = %.3g (r1 + r2)' % (d / (2 * r)))
for agr in (True, False):
    for motion in ('translation', 'rotation'):
        got, expected = run(agr, motion)
        print('avoidGranularRatcheting %d, %-11s: |epsT| = %.6e, bdem kinematics %.6e, ratio %.6f '
              '((r1 + r2) / d = %.6f)' % (agr, motion, got, expected, got / expected, 2 * r / d))
sys.stdout.flush()
