# Checks that the YADE set-up of triaxial_yade.py carries in.triaxial's contact law, on single contacts of two
# unequal spheres (seconds):
#
#   yade -n -j1 -x check_law.py        (exit status 0: all checks pass; 1: a check failed)
#
# Three pairs, R1 = 1.0 mm, R2 = 1.8 mm (YADE's own rules are off by the factor 1.8 in kn there), overlap 2 um,
# same engines and functors as triaxial_yade.py, bodies moved kinematically (non-dynamic), no damping:
#   normal: Fn = kn delta with ours kn = pi Rmin^2 Emod / (R1 + R2)                                (1e-9)
#   shear:  pair moved tangentially at constant speed: |Fs| = ks * s until fric Fn, then fric Fn   (0.1 %, 1e-9)
#   rolling: one sphere turned about an axis in the tangent plane: |M| = kr * theta until
#            rfric Rbar Fn, then that limit; the moment opposes the turn                           (0.1 %, 1e-9)
#   twisting: one sphere turned about the normal: no moment (ours has no twisting resistance)
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import law_mapping  # noqa: E402
from yade import utils  # noqa: E402

EMOD, KRATIO, FRIC, RFRIC = 2.5e7, 2.0, 0.65, 0.2
R1, R2, DELTA, DT = 1.0e-3, 1.8e-3, 2.0e-6, 2.5e-6
failures = []


def check(name, got, want, rel):
    ok = abs(got - want) <= rel * abs(want)
    print('[check_law] %-58s %.9e  expected %.9e  %s' % (name, got, want, 'ok' if ok else 'FAIL'))
    if not ok:
        failures.append(name)


O.dt = DT
mat = CohFrictMat(density=2650.0, momentRotationLaw=True, isCohesive=False, normalCohesion=-1.0,
                  shearCohesion=-1.0, fragile=True,
                  **law_mapping.yade_material_parameters(EMOD, KRATIO, FRIC, RFRIC))
O.materials.append(mat)
pairs = {}
for k, name in enumerate(('shear', 'roll', 'twist')):
    y0 = 0.05 * k
    a = O.bodies.append(utils.sphere((0, y0, 0), R1, material=mat, fixed=True))
    b = O.bodies.append(utils.sphere((R1 + R2 - DELTA, y0, 0), R2, material=mat, fixed=True))
    pairs[name] = (a, b)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=-0.2),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D(avoidGranularRatcheting=False, updateRotations=False)],
                    [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys()],
                    [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, always_use_moment_law=True)]),
    NewtonIntegrator(damping=0.0, gravity=(0, 0, 0)),
]
O.step()
kn_y, ks_y, kr_y, ml_y = law_mapping.yade_rule(R1, R2, EMOD, KRATIO, RFRIC)
kn, ks, kr, mlim = law_mapping.ours(R1, R2, EMOD, KRATIO, RFRIC)
I = O.interactions[pairs['shear'][0], pairs['shear'][1]]
check('YADE rule kn (before the mapping)', I.phys.kn, kn_y, 1e-12)
check('YADE rule kr (before the mapping)', I.phys.kr, kr_y, 1e-12)
check('YADE rule moment limit factor (before the mapping)', I.phys.maxRollPl, ml_y, 1e-12)
for a, b in pairs.values():
    law_mapping.apply_ours(O.interactions[a, b].phys, R1, R2, EMOD, KRATIO, RFRIC)
O.step()
fn = kn * DELTA
check('normal force = ours kn * delta', O.interactions[pairs['shear'][0], pairs['shear'][1]].phys.normalForce.norm(),
      fn, 1e-9)

# shear: the big sphere moves along y at v; slip after s = fric Fn / ks
v = 1.0e-4
a, b = pairs['shear']
O.bodies[b].state.vel = Vector3(0, v, 0)
s_slip = FRIC * fn / ks
n_el = int(0.8 * s_slip / (v * DT))
O.run(n_el, True)
I = O.interactions[a, b]
check('shear force, elastic (80 % of the slip distance)', I.phys.shearForce.norm(), ks * v * n_el * DT, 1e-3)
O.run(n_el, True)
I = O.interactions[a, b]
check('shear force, sliding = fric * Fn', I.phys.shearForce.norm(), FRIC * I.phys.normalForce.norm(), 1e-9)
O.bodies[b].state.vel = Vector3(0, 0, 0)

# rolling: the big sphere turns about z (in the tangent plane) at w; moment limit after theta = limit / kr
a, b = pairs['roll']
w = 1.0
O.bodies[b].state.angVel = Vector3(0, 0, w)
I = O.interactions[a, b]
th_lim = mlim * I.phys.normalForce.norm() / kr
n_el = int(0.8 * th_lim / (w * DT))
O.run(n_el, True)
I = O.interactions[a, b]
check('rolling moment, elastic (80 % of the limit angle)', I.phys.moment_bending.norm(), kr * w * n_el * DT, 1e-3)
torque_dot_w = O.forces.t(b).dot(O.bodies[b].state.angVel)
print('[check_law] moment on the turning sphere . its angular velocity = %.3e (must be < 0): %s' %
      (torque_dot_w, 'ok' if torque_dot_w < 0 else 'FAIL'))
if not torque_dot_w < 0:
    failures.append('moment direction')
O.run(n_el, True)
I = O.interactions[a, b]
check('rolling moment at the limit = rfric * Rbar * Fn', I.phys.moment_bending.norm(),
      mlim * I.phys.normalForce.norm(), 1e-9)

# twisting: turn about the normal (x): no moment
a, b = pairs['twist']
O.bodies[b].state.angVel = Vector3(w, 0, 0)
O.run(200, True)
I = O.interactions[a, b]
mt = (I.phys.moment_twist + I.phys.moment_bending).norm()
print('[check_law] twisting: moment %.3e N m after %.2e rad (must be 0): %s' %
      (mt, 200 * w * DT, 'ok' if mt == 0 else 'FAIL'))
if mt != 0:
    failures.append('twisting moment')

print('[check_law] %s' % ('all checks pass' if not failures else 'FAILED: ' + ', '.join(failures)))
sys.exit(1 if failures else 0)
