# Peer check of inputs/in.triaxial with YADE, an independent DEM code: the same particles, the same contact law,
# the same drained triaxial compression in a periodic cell.
#
#   yade -n -j1 -x triaxial_yade.py PACKING.data OUT.csv [--eps-end 0.30] [--erate 0.5] [options]
#
# PACKING.data: the confined specimen in.triaxial writes (${out}/packing.data, LIGGGHTS write_data, read by
# packing_to_yade.py). OUT.csv: the same columns and sign conventions as in.triaxial's triaxial.csv
# (compression positive; eps_a_pct = -100 (Lz/Lz0 - 1), eps_v_pct = -100 (V/V0 - 1): contraction positive).
# The step column counts the shearing steps (in.triaxial's counts LIGGGHTS' steps from the start of the run).
# OUT.json (next to OUT.csv): the start-up numbers (stress of the packing as read, after settling), timings;
# written after each stage, so a run that stops keeps what it had.
# `--help` lists every option. README.md (this folder) states the law mapping and what differs.
#
# Stages:
#   0. the packing as read, at rest, friction 0.65: the contacts are created (one step, nothing moves), their
#      stiffnesses are set per contact to ours (mapping below), one more step without motion gives the stress
#      of the packing as read: the kn check (in.triaxial confined it to 50 kPa with the same kn and overlaps);
#   1. settling (default on): the packing file holds no contact history (shear springs, rolling moments), so
#      the specimen is brought back to 50 kPa isotropic at rest by the servo, friction already 0.65, as
#      in.triaxial's own `prepare read` does; --no-settle shears at once;
#   2. shearing: velGrad_zz = -erate (true strain rate: Lz = Lz0 exp(-erate t)), xx and yy servoed to p_conf,
#      as fix servo/periodic mode triax; shear_steps = round(-ln(1 - eps_end) / erate / dt) as in in.triaxial.
import argparse
import json
import math
import os
import sys
import time

_here = os.path.dirname(os.path.abspath(sys.argv[0]))
sys.path.insert(0, _here)
from packing_to_yade import read_packing  # noqa: E402
import law_mapping  # noqa: E402

import yade  # noqa: E402
from yade import utils  # noqa: E402  (O, Matrix3, engines: YADE's globals under `yade -x`)

ap = argparse.ArgumentParser(prog='yade -n -j1 -x triaxial_yade.py', description=
                             'YADE peer of inputs/in.triaxial (see the header of this file)')
ap.add_argument('packing', help='LIGGGHTS write_data file of the confined specimen (packing.data)')
ap.add_argument('out_csv', help='output CSV (triaxial.csv columns)')
ap.add_argument('--eps-end', type=float, default=0.30, help='final axial (engineering) strain [-], default 0.30')
ap.add_argument('--erate', type=float, default=0.5, help='axial true strain rate [1/s], default 0.5')
ap.add_argument('--dt', type=float, default=2.5e-6, help='time step [s], default 2.5e-6')
ap.add_argument('--emod', type=float, default=2.5e7, help='PFC effective modulus Emod [Pa], default 2.5e7')
ap.add_argument('--kratio', type=float, default=2.0, help='kn/ks, default 2')
ap.add_argument('--fric', type=float, default=0.65, help='sliding friction coefficient, default 0.65')
ap.add_argument('--rfric', type=float, default=0.2, help='rolling friction coefficient, default 0.2')
ap.add_argument('--damp', type=float, default=0.5, help='local (Cundall) damping, default 0.5')
ap.add_argument('--p-conf', type=float, default=5.0e4, help='confining stress [Pa], default 5e4')
ap.add_argument('--n-out', type=int, default=300, help='output rows during shearing, default 300')
ap.add_argument('--law', choices=('ours', 'native'), default='ours',
                help='ours: kn, ks, kr and the moment limit of every contact set to in.triaxial\'s (default); '
                     'native: YADE\'s own radius rules, equal to ours only for equal radii (for measuring the '
                     'mapping\'s effect)')
ap.add_argument('--fix-every', type=int, default=1,
                help='steps between two passes that give new contacts our stiffnesses (default 1: every step; '
                     'the lag of 20 steps used before 2026-12-21 lowered the angle at 10 %% by 0.4 deg, '
                     'bench/peer_yade/README.md)')
ap.add_argument('--servo-every', type=int, default=5,
                help='steps between two servo updates (gain scaled by it, as fix servo/periodic every N); default 5')
ap.add_argument('--verlet', type=float, default=0.2,
                help='collider sweep distance as a fraction of the smallest radius (in.triaxial: skin 0.2 rmin)')
ap.add_argument('--gain-every', type=int, default=1000, help='steps between servo gain updates (default 1000)')
ap.add_argument('--alpha', type=float, default=0.5, help='servo gain factor alpha (as fix servo/periodic)')
ap.add_argument('--r50', type=float, default=None,
                help='radius for the servo\'s mean stiffness K = pi r50 Emod / 2 [m]; default: psd_r50 of '
                     'inputs/data/toyoura_psd_x12.vars, else the mass-median radius of the packing')
ap.add_argument('--progress-pct', type=float, default=1.0, help='progress line every this %% of the shearing (1)')
ap.add_argument('--diag', action='store_true',
                help='with each progress line: shares of the contacts sliding and at the rolling limit, and a check '
                     'that every contact carries our stiffnesses')
ap.add_argument('--timing', action='store_true', help='print YADE\'s per-engine timing table at the end')
ap.add_argument('--no-settle', dest='settle', action='store_false', help='shear at once (no settling stage)')
ap.add_argument('--settle-max-steps', type=int, default=200000, help='step budget of the settling, default 2e5')
ap.add_argument('--settle-tol', type=float, default=0.01, help='settled: |p / p_conf - 1| below this (0.01)')
ap.add_argument('--settle-ke', type=float, default=1.0e-9,
                help='settled: translational fluctuation kinetic energy per particle below this [J] (1e-9)')
ap.add_argument('--settle-maxrate', type=float, default=2.0, help='servo rate limit while settling [1/s] (2)')
args = ap.parse_args(sys.argv[1:])
if not (0.0 < args.eps_end < 1.0 and args.erate > 0 and args.dt > 0 and args.fix_every >= 1
        and args.n_out >= 1 and args.gain_every >= 1 and args.servo_every >= 1):
    ap.error('need 0 < eps_end < 1, erate > 0, dt > 0 and fix_every, n_out, gain_every, servo_every >= 1')

wall0 = time.time()
pk = read_packing(args.packing)
N = pk.n
radius = list(pk.r)


def log(msg):
    print('[triaxial_yade] ' + msg, flush=True)


log('%s: %d particles, box %.5e x %.5e x %.5e m, porosity %.4f, radii %.4e .. %.4e m (%d classes)' %
    (args.packing, N, pk.L[0], pk.L[1], pk.L[2], pk.porosity(), min(radius), max(radius),
     len(pk.radius_classes())))

# ---------------- servo mean stiffness, as in.triaxial: kn_mean = pi * psd_r50 * emod / 2 ----------------
r50 = args.r50
if r50 is None:
    vars_file = os.path.join(_here, '..', '..', 'inputs', 'data', 'toyoura_psd_x12.vars')
    try:
        for line in open(vars_file):
            w = line.split()
            if len(w) >= 4 and w[0] == 'variable' and w[1] == 'psd_r50':
                r50 = float(w[3])
    except OSError:
        pass
if r50 is None:
    by_r = sorted(zip(radius, (r ** 3 for r in radius)))
    half, acc = 0.5 * sum(m for _, m in by_r), 0.0
    for r, m in by_r:
        acc += m
        if acc >= half:
            r50 = r
            break
K_MEAN = math.pi * r50 * args.emod / 2.0

# ---------------- scene ----------------
O.periodic = True
O.cell.hSize = Matrix3(pk.L[0], 0, 0, 0, pk.L[1], 0, 0, 0, pk.L[2])
O.dt = args.dt
# YADE's own rules (Ip2_CohFrictMat_CohFrictMat_CohFrictPhys, 2023.02a) with the parameters of
# law_mapping.yade_material_parameters() equal ours for equal radii (the median pair); with --law ours every
# contact is then given ours exactly (fix_phys below; law_mapping.py has both sets of formulas).
RHO = sum(pk.rho) / N
mat = CohFrictMat(density=RHO, momentRotationLaw=True, isCohesive=False, normalCohesion=-1.0, shearCohesion=-1.0,
                  fragile=True, label='sand',
                  **law_mapping.yade_material_parameters(args.emod, args.kratio, args.fric, args.rfric))
O.materials.append(mat)
if max(abs(r / RHO - 1.0) for r in pk.rho) > 1e-9:
    log('WARNING: several densities in the packing (%g .. %g kg/m3); their mean %g is used for all' %
        (min(pk.rho), max(pk.rho), RHO))
for x, r in zip(pk.pos, radius):
    O.bodies.append(utils.sphere(Vector3(x[0], x[1], x[2]), r, material=mat))
V_SOLID = sum(4.0 / 3.0 * math.pi * r ** 3 for r in radius)

O.timingEnabled = args.timing
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=-args.verlet, label='collider'),
    InteractionLoop(
        # avoidGranularRatcheting=False: relative velocity at the contact point (mid-overlap lever arms
        # R - delta/2, as LIGGGHTS' surface model), translation unscaled; updateRotations=False: the total
        # rotations (quaternions) are not needed by the incremental moment law
        [Ig2_Sphere_Sphere_ScGeom6D(avoidGranularRatcheting=False, updateRotations=False)],
        [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys()],
        [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True, always_use_moment_law=True)],
        label='iloop'),
    NewtonIntegrator(damping=args.damp, gravity=(0, 0, 0), label='newton'),
    PyRunner(command='fix_phys()', iterPeriod=args.fix_every, label='fixer'),
    PyRunner(command='servo()', iterPeriod=args.servo_every, label='servoer'),
]

# ---------------- our contact law on every contact (stage 0 and every fix_every steps) ----------------
MARK = law_mapping.MARK   # CohFrictPhys.unpMax of a contact already seen (unused by the law here)
S_L2 = [0.0, 0.0, 0.0]   # sum over contacts of l_k^2 (branch vector components), for the servo gain
n_fixed = [0]


def ours(r1, r2):
    """kn, ks, kr, moment-limit factor of in.triaxial's rrlinear law (doc/rrlinear.md) for radii r1, r2"""
    return law_mapping.ours(r1, r2, args.emod, args.kratio, args.rfric)


def fix_phys(update_gain=False):
    """Give contacts made since the last pass our stiffnesses; they lived at most fix_every steps with YADE's
    (at the median pair equal to ours), over an overlap that grew from zero: the forces are scaled with the
    stiffness (exact for an elastic history). Every gain_every steps also sums the branch vectors."""
    if update_gain is False:
        update_gain = (O.iter % args.gain_every) < args.fix_every
    s = [0.0, 0.0, 0.0]
    for I in O.interactions:
        if not I.isReal:
            continue
        p = I.phys
        if update_gain:
            g = I.geom
            lc = radius[I.id1] + radius[I.id2] - g.penetrationDepth
            nv = g.normal
            s[0] += (lc * nv[0]) ** 2
            s[1] += (lc * nv[1]) ** 2
            s[2] += (lc * nv[2]) ** 2
        if p.unpMax == MARK:
            continue
        if args.law == 'ours':
            law_mapping.apply_ours(p, radius[I.id1], radius[I.id2], args.emod, args.kratio, args.rfric)
            n_fixed[0] += 1
        else:
            p.unpMax = MARK
    if update_gain:
        S_L2[:] = s


# ---------------- servo, as fix servo/periodic: rate_k = G_k (sigma_k - target), |rate_k| <= maxrate ------------
# G_k = alpha V / (K sum_c l_ck^2 N dt), N = servo_every, K = pi r50 Emod / 2
servo_state = {'mode': 'hold', 'maxrate': 0.0, 'axes': (), 'rate_z': 0.0}
last_sigma = [0.0, 0.0, 0.0]


def stress_kPa():
    """contact stress, compression positive, kPa (utils.getStress: interactions only, tension positive)"""
    s = utils.getStress()
    return [-s[0, 0] / 1e3, -s[1, 1] / 1e3, -s[2, 2] / 1e3]


def servo():
    sig = stress_kPa()
    last_sigma[:] = sig
    st = servo_state
    if st['mode'] == 'hold':
        return
    V = O.cell.volume
    rates = [0.0, 0.0, 0.0]
    for k in st['axes']:
        if S_L2[k] > 0:
            G = args.alpha * V / (K_MEAN * S_L2[k] * args.servo_every * O.dt)
            r = G * (sig[k] * 1e3 - args.p_conf)
            rates[k] = max(-st['maxrate'], min(st['maxrate'], r))
        else:
            rates[k] = -st['maxrate']  # no contacts: compact at the limit
    if st['mode'] == 'triax':
        rates[2] = st['rate_z']
    O.cell.velGrad = Matrix3(rates[0], 0, 0, 0, rates[1], 0, 0, 0, rates[2])


def fluct_ke_per_particle():
    vg = O.cell.velGrad
    e = 0.0
    for b in O.bodies:
        v = b.state.vel - vg * b.state.pos
        e += 0.5 * b.state.mass * v.squaredNorm()
    return e / N


def coordination():
    return 2.0 * O.interactions.countReal() / N


def contact_diag():
    """shares of the contacts at the sliding limit and at the rolling-moment limit (within 0.1 %), and checks
    that every contact carries our stiffnesses"""
    n = nslide = nroll = nbad = 0
    for I in O.interactions:
        if not I.isReal:
            continue
        p = I.phys
        n += 1
        fn = p.normalForce.norm()
        if fn <= 0:
            continue
        if p.shearForce.norm() >= 0.999 * args.fric * fn:
            nslide += 1
        if p.moment_bending.norm() >= 0.999 * p.maxRollPl * fn:
            nroll += 1
        if args.law == 'ours' and p.unpMax == MARK:
            kn, ks, kr, mlim = ours(radius[I.id1], radius[I.id2])
            if abs(p.kn / kn - 1) > 1e-12 or abs(p.ks / ks - 1) > 1e-12 or abs(p.kr / kr - 1) > 1e-12 \
                    or abs(p.maxRollPl / mlim - 1) > 1e-12:
                nbad += 1
    return 'contacts %d: sliding %.1f %%, at rolling limit %.1f %%, not ours %d' % (
        n, 100.0 * nslide / max(n, 1), 100.0 * nroll / max(n, 1), nbad)


def porosity():
    return 1.0 - V_SOLID / O.cell.volume


summary = {'packing': os.path.abspath(args.packing), 'N': N, 'box_m': list(pk.L), 'args': vars(args),
           'yade_version': yade.config.version, 'K_mean_N_per_m': K_MEAN}

# ---------------- stage 0: contacts of the packing as read, no motion ----------------
for b in O.bodies:
    b.state.vel = Vector3(0, 0, 0)
    b.state.angVel = Vector3(0, 0, 0)
newton.dead = True
fixer.dead = True
O.step()                                   # creates the contacts (YADE's rules), computes their forces
s_native = stress_kPa()
nc0 = O.interactions.countReal()
summary_nall0 = len(O.interactions)
fix_phys(update_gain=True)                 # ours on every contact
O.step()                                   # forces again, with our stiffnesses; nothing has moved
s_ours = stress_kPa()
newton.dead = False
fixer.dead = False
log('stage 0 (the packing as read, %d contacts, coordination %.3f, no motion): stress xx yy zz = '
    '%.3f %.3f %.3f kPa, mean %.3f kPa with our per-contact kn (YADE\'s own radius rule: mean %.3f kPa)' %
    (nc0, 2.0 * nc0 / N, s_ours[0], s_ours[1], s_ours[2], sum(s_ours) / 3, sum(s_native) / 3))
summary['stage0'] = {'contacts': nc0, 'interactions_incl_potential': summary_nall0, 'coordination': 2.0 * nc0 / N,
                     'porosity': porosity(),
                     'stress_kPa_ours_law': s_ours, 'mean_kPa_ours_law': sum(s_ours) / 3,
                     'stress_kPa_yade_rule': s_native, 'mean_kPa_yade_rule': sum(s_native) / 3}


def write_summary():
    summary['wall_total_s'] = time.time() - wall0
    with open(os.path.splitext(args.out_csv)[0] + '.json', 'w') as f:
        json.dump(summary, f, indent=1)


write_summary()


def run_timed(n):
    t = time.time()
    O.run(n, True)
    return time.time() - t


# ---------------- stage 1: settling at p_conf, friction 0.65 ----------------
if args.settle:
    servo_state.update(mode='iso', axes=(0, 1, 2), maxrate=args.settle_maxrate)
    done, steps, t_settle = False, 0, 0.0
    while steps < args.settle_max_steps:
        t_settle += run_timed(1000)
        steps += 1000
        last_sigma[:] = stress_kPa()
        p = sum(last_sigma) / 3
        ek = fluct_ke_per_particle()
        if steps % 10000 == 0:
            log('settling: step %d, mean stress %.3f kPa (%.3f %.3f %.3f), porosity %.4f, KE/particle %.2e J' %
                (steps, p, last_sigma[0], last_sigma[1], last_sigma[2], porosity(), ek))
        if abs(p * 1e3 / args.p_conf - 1) < args.settle_tol and ek < args.settle_ke:
            done = True
            break
    log('settling %s after %d steps (%.1f s): mean stress %.3f kPa, porosity %.4f, coordination %.3f' %
        ('done' if done else 'NOT converged (budget)', steps, t_settle, sum(last_sigma) / 3, porosity(),
         coordination()))
    summary['settle'] = {'converged': done, 'steps': steps, 'wall_s': t_settle, 'stress_kPa': list(last_sigma),
                         'porosity': porosity(), 'coordination': coordination(),
                         'ke_per_particle_J': fluct_ke_per_particle()}
    write_summary()

# ---------------- stage 2: shearing ----------------
shear_steps = int(round(-math.log(1.0 - args.eps_end) / args.erate / args.dt))
every_out = shear_steps // args.n_out + (1 if shear_steps < args.n_out else 0)
L0 = O.cell.size
Lz0, V0 = L0[2], O.cell.volume
servo_state.update(mode='triax', axes=(0, 1), maxrate=2.0 * args.erate + 1.0, rate_z=-args.erate)
servo()                                    # sets velGrad for the first shearing step
csv = open(args.out_csv, 'w')
csv.write('step,eps_a_pct,sigma1_kPa,sigma3_kPa,stress_ratio,phi_mob_deg,eps_v_pct,porosity,coordination\n')


def row(step):
    last_sigma[:] = stress_kPa()
    s1 = last_sigma[2]
    s3 = 0.5 * (last_sigma[0] + last_sigma[1])
    ratio = s1 / s3 if s3 != 0 else float('nan')
    phi = math.degrees(math.asin(max(-1.0, min(1.0, (ratio - 1.0) / (ratio + 1.0))))) if ratio > 0 else float('nan')
    ea = -100.0 * (O.cell.size[2] / Lz0 - 1.0)
    ev = -100.0 * (O.cell.volume / V0 - 1.0)
    csv.write('%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n' %
              (step, ea, s1, s3, ratio, phi, ev, porosity(), coordination()))
    csv.flush()
    return ea, ratio, phi, ev


log('shearing: %d steps to %.1f %% axial strain at %g 1/s, output every %d steps' %
    (shear_steps, 100 * args.eps_end, args.erate, every_out))
row(0)
t_shear, done_steps = 0.0, 0
next_print = max(1, int(shear_steps * args.progress_pct / 100.0))
while done_steps < shear_steps:
    n = min(every_out, shear_steps - done_steps)
    dtw = run_timed(n)
    t_shear += dtw
    done_steps += n
    ea, ratio, phi, ev = row(done_steps)
    if done_steps >= next_print or done_steps == shear_steps:
        next_print += max(1, int(shear_steps * args.progress_pct / 100.0))
        left = t_shear / done_steps * (shear_steps - done_steps)
        log('step %d/%d (%.1f %%), %.1f s left: eps_a %.3f %%, sigma1/sigma3 %.4f, phi %.2f deg, eps_v %.3f %%, '
            'sigma3 %.2f kPa, %.2f s/1000 steps' % (done_steps, shear_steps, 100.0 * done_steps / shear_steps, left,
                                                    ea, ratio, phi, ev, 0.5 * (last_sigma[0] + last_sigma[1]),
                                                    1000.0 * t_shear / done_steps))
        if args.diag:
            log('  ' + contact_diag())
csv.close()
if args.timing:
    from yade import timing
    timing.stats()
summary['shear'] = {'steps': shear_steps, 'wall_s': t_shear, 's_per_1000_steps': 1000.0 * t_shear / shear_steps,
                    'contacts_given_our_law': n_fixed[0], 'final_row': {'eps_a_pct': ea, 'stress_ratio': ratio,
                                                                         'phi_mob_deg': phi, 'eps_v_pct': ev}}
write_summary()
log('done: %s, %.1f s wall (shearing %.2f s per 1000 steps)' % (args.out_csv, summary['wall_total_s'],
                                                                 summary['shear']['s_per_1000_steps']))
O.exitNoBacktrace() if hasattr(O, 'exitNoBacktrace') else sys.exit(0)
