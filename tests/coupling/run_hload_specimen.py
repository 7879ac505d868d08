"""The prepared specimen of the horizontal loading test, checked by force balance (doc/hload_specimen.md).

Runs inputs/in.hload to the end of the preparation (rigid plates, a few steps of loading) with
`-var dump_contacts 1`, which dumps every particle-particle and particle-wall contact (positions, force, contact
point) at the step on which in.hload measures the prepared specimen (the last rows at head displacement 0 of
specimen_stress.csv and centre_stress.csv). From the contact list alone, independently of LIGGGHTS' computes:

  * horizontal sections at 1/4, 1/2 and 3/4 of the height: the vertical forces of the contacts whose branch crosses
    the plane (on the part above), plus the vertical friction of the side walls on the particles above, plus the
    weight of the particles above, must carry the top wall's force. The residual is the out-of-balance force of
    the part above (the preparation stops at rest to a kinetic-energy criterion, not at exact statics) and must
    stay below TOL_SECTION of the top force. The section is also split into the disc under the measurement sphere
    (radius W/3) and the rest, to show where the vertical load goes (reported);
  * the measurement spheres (compute measure/sphere, in specimen_stress.csv) against the Love-Weber average
    recomputed here from the contacts: (1 - n) / sum V_p * sum_p sum_c 1/2 (x_p - x_q) (x) f_c over the particles
    whose centres are inside, n from the exact lens volumes: to TOL_SPHERE (printed digits of the dump);
  * the whole-specimen average of in.hload (particle-particle virial + sum r_p |f_wall|, include/hload_stress.in)
    against the exact one recomputed here (wall branches x_p - x_c from the dumped contact points): to TOL_WHOLE
    (in.hload's wall branch is r_p, the exact one r_p minus the overlap).

usage: python3 -m pytest run_hload_specimen.py [--particles N (1500)] [--psd NAME (toyoura_psd_x36)]
                                                                     run in.hload and check
       python3 -m pytest run_hload_specimen.py --analyse OUT_DIR [--gravity G (9.81)]
                                                                     only check a run made with dump_contacts 1
(lmp, mpiexec, sources from the DSPILE_* environment)
"""
import math
import os

import numpy as np
import pytest

from dspile_checks import LMP, SRC, MPIEXEC, need, option, read_csv, run as run_guarded

TOL_SECTION = 0.02   # of the top force: the out-of-balance force left after the hold (measured: 0.1 % at 10000 particles,
                     # up to 1.1 % at 2000 x36; a missing contact or wall would leave far more)
TOL_SPHERE = 1e-6    # relative (the dumps have 12 significant digits)
TOL_WHOLE = 0.01     # relative: overlap / radius of the wall contacts (measured below 0.3 %)
GUARD = 900.0
SPHERE_R = 0.06 / 3.0   # m: in.hload's measurement spheres have the radius W/3 (W = 0.06 m, in.hload's default)


def last_block(path):
    """Rows of the last snapshot of a LIGGGHTS dump (local or custom) and its step."""
    lines = open(path).read().splitlines()
    starts = [k for k, l in enumerate(lines) if l.startswith('ITEM: TIMESTEP')]
    s = starts[-1]
    step = int(lines[s + 1])
    n = int(lines[s + 3])
    rows = [[float(v) for v in l.split()] for l in lines[s + 9:s + 9 + n]]
    return step, np.array(rows).reshape(n, -1)


def csv_row_at(path, step):
    """The row of a step (the last dump of the hold: the specimen the loading starts from)."""
    at = [r for r in read_csv(path) if int(r['step']) == step]
    return at[0] if at else None


def lens_volume(R, r, d):
    """Volume of sphere (radius r, centre distance d) inside the sphere of radius R."""
    v = np.zeros_like(d)
    full = d <= R - r
    v[full] = 4.0 / 3.0 * math.pi * r[full] ** 3
    part = (d < R + r) & ~full
    dd, rr = d[part], r[part]
    v[part] = math.pi * (R + rr - dd) ** 2 * (dd ** 2 + 2 * dd * (R + rr) - 3 * (R - rr) ** 2) / (12 * dd)
    return v


def analyse(out, gravity):
    """the checks of the run in folder out (made with that gravity [m/s2]): name -> (passed, message)"""
    results = {}
    step_a, A = last_block(os.path.join(out, 'contacts_atoms.dump'))
    step_p, P = last_block(os.path.join(out, 'contacts_pp.dump'))
    step_w, Wd = last_block(os.path.join(out, 'contacts_pw.dump'))
    row = csv_row_at(os.path.join(out, 'specimen_stress.csv'), step_a)
    results['dumps'] = (step_a == step_p == step_w and row is not None and row['head_disp_mm'] == 0.0,
                        'the contact dumps are not of one step with a row in specimen_stress.csv at head displacement '
                        f'0: steps {step_a} {step_p} {step_w}')
    if row is None:
        return results
    sand = A[:, 1] == 1
    A = A[sand]
    ids = A[:, 0].astype(int)
    idx = {i: k for k, i in enumerate(ids)}
    R, M, X = A[:, 2], A[:, 3], A[:, 4:7]
    # particle-particle contacts: on 2 ranks a pair across the boundary is listed by both: keep one
    pairs = {}
    for r in P:
        a, b = int(r[6]), int(r[7])
        if a not in idx or b not in idx:
            continue
        key = (min(a, b), max(a, b))
        pairs[key] = r[9:12] if a < b else -r[9:12]    # force on the particle with the smaller id
    keys = np.array(list(pairs), dtype=int).reshape(-1, 2)
    F = np.array([pairs[tuple(k)] for k in keys]).reshape(-1, 3)
    ia = np.array([idx[k] for k in keys[:, 0]], dtype=int)
    ib = np.array([idx[k] for k in keys[:, 1]], dtype=int)
    xa, xb = X[ia], X[ib]
    # particle-wall contacts (force on the particle, contact point = columns 1-3)
    walls = {}
    for r in Wd:
        if int(r[8]) in idx:
            walls[(int(r[6]), int(r[7]), int(r[8]))] = r
    Wd = np.array(list(walls.values())).reshape(-1, 15)
    wk = np.array([idx[int(i)] for i in Wd[:, 8]], dtype=int)
    wF, wC = Wd[:, 9:12], Wd[:, 0:3]
    print(f'     step {step_a}: {len(ids)} sand particles, {len(F)} particle-particle and {len(wk)} particle-wall '
          f'contacts')

    # the box from the wall contacts: each wall is a plane x, y or z = const
    def plane(axis, side):
        sel = np.abs(wF[:, axis]) > 0.9 * np.linalg.norm(wF, axis=1)
        sel &= (wC[:, axis] < X[wk, axis]) if side == 'lo' else (wC[:, axis] > X[wk, axis])
        return sel, float(np.median(wC[sel, axis])) if sel.any() else float('nan')
    (_, xl), (_, xr) = plane(0, 'lo'), plane(0, 'hi')
    (_, yl), (_, yr) = plane(1, 'lo'), plane(1, 'hi')
    (_, zb), (_, zt) = plane(2, 'lo'), plane(2, 'hi')
    top = np.abs(wC[:, 2] - zt) < 1e-9 * max(zt, 1.0) + 1e-7
    side = ~top & ~(np.abs(wC[:, 2] - zb) < 1e-7)
    Lx, Ly, Hs = xr - xl, yr - yl, zt - zb
    F_top = -wF[top, 2].sum()
    print(f'     specimen x {xl * 1e3:.2f}..{xr * 1e3:.2f} mm, y {yl * 1e3:.2f}..{yr * 1e3:.2f} mm, '
          f'z {zb * 1e3:.2f}..{zt * 1e3:.2f} mm; top wall force {F_top:.3f} N ({F_top / (Lx * Ly) / 1e3:.2f} kPa)')

    # horizontal sections
    cx, cy, rs = 0.5 * (xl + xr), 0.5 * (yl + yr), SPHERE_R   # section disc under the spheres
    worst = 0.0
    print('     section  crossing [N]  wall shear [N]  weight [N]  residual      sigma_zz: mean  disc r=W/3  rest')
    for frac in (0.25, 0.5, 0.75):
        z0 = zb + frac * Hs
        below_a, below_b = xa[:, 2] < z0, xb[:, 2] < z0
        cross = below_a != below_b
        fz_up = np.where(below_a[cross], -F[cross, 2], F[cross, 2])   # on the particle above the plane
        t = (z0 - xa[cross, 2]) / (xb[cross, 2] - xa[cross, 2])
        pxy = xa[cross, :2] + t[:, None] * (xb[cross, :2] - xa[cross, :2])
        disc = np.hypot(pxy[:, 0] - cx, pxy[:, 1] - cy) < rs
        above = X[:, 2] > z0
        shear = wF[side & above[wk], 2].sum()
        weight = -M[above].sum() * gravity
        residual = fz_up.sum() + shear + weight - F_top
        worst = max(worst, abs(residual) / F_top)
        a_disc = math.pi * rs ** 2
        print(f'     {frac:4.2f} H   {fz_up.sum():10.3f}  {shear:12.4f}  {weight:10.4f}  {residual:+8.3f} N '
              f'({residual / F_top:+.2%})  {fz_up.sum() / (Lx * Ly) / 1e3:6.2f}  '
              f'{fz_up[disc].sum() / a_disc / 1e3:6.2f}  {fz_up[~disc].sum() / (Lx * Ly - a_disc) / 1e3:6.2f} kPa')
    results['sections'] = (worst < TOL_SECTION, f'horizontal sections carry the top force only within {worst:.3%}, '
                                                f'{TOL_SECTION:.0%} allowed')

    # measurement spheres: Love-Weber from the contacts
    Vp = 4.0 / 3.0 * math.pi * R ** 3
    spheres = {w[0]: [float(v) for v in w[1:5]] for w in
               (l.split() for l in open(os.path.join(out, 'measurement_spheres.txt')) if not l.startswith('#'))}
    for tag, frac in (('q1', 0.25), ('mid', 0.5), ('q3', 0.75)):
        c, rs = np.array(spheres[tag][:3]), spheres[tag][3]   # where in.hload put them (at the start of the hold)
        d = np.linalg.norm(X - c, axis=1)
        inside = d < rs
        n = 1.0 - lens_volume(rs, R, d).sum() / (4.0 / 3.0 * math.pi * rs ** 3)
        br = xa - xb
        Wt = 0.5 * (np.einsum('ki,kj->ij', br[inside[ia]], F[inside[ia]]) +
                    np.einsum('ki,kj->ij', br[inside[ib]], F[inside[ib]]))
        s = (1.0 - n) / Vp[inside].sum() * Wt / 1e3
        got = [row[f'sphere_{tag}_{a}_kPa'] for a in ('xx', 'yy', 'zz')]
        err = max(abs(g_ - s[k, k]) for k, g_ in enumerate(got)) / max(abs(s[k, k]) for k in range(3))
        print(f'     sphere at {frac:.2f} H: measure/sphere {got[0]:.3f} {got[1]:.3f} {got[2]:.3f} kPa, '
              f'from the contacts {s[0, 0]:.3f} {s[1, 1]:.3f} {s[2, 2]:.3f} kPa ({inside.sum()} particles, n {n:.4f})')
        results[f'sphere_{tag}'] = (err < TOL_SPHERE, f'sphere at {frac:.2f} H: measure/sphere differs from the '
                                    f'Love-Weber average of the dumped contacts by {err:.2e}, {TOL_SPHERE:g} allowed')

    # whole specimen, exact wall branches
    V = Lx * Ly * Hs
    Wpp = np.einsum('ki,kj->ij', xa - xb, F)
    Wpw = np.einsum('ki,kj->ij', X[wk] - wC, wF)
    whole = np.diag(Wpp + Wpw) / V / 1e3
    got = [row[f'whole_{a}_kPa'] for a in ('xx', 'yy', 'zz')]
    walls_kpa = [row['wall_x_kPa'], row['wall_y_kPa'], row['wall_z_kPa']]
    err = max(abs(g_ - w) / abs(w) for g_, w in zip(got, whole))
    print(f'     whole specimen: in.hload {got[0]:.3f} {got[1]:.3f} {got[2]:.3f} kPa, exact branches {whole[0]:.3f} '
          f'{whole[1]:.3f} {whole[2]:.3f} kPa (particle-particle part only {np.diag(Wpp)[0] / V / 1e3:.3f} '
          f'{np.diag(Wpp)[1] / V / 1e3:.3f} {np.diag(Wpp)[2] / V / 1e3:.3f}); walls {walls_kpa[0]:.3f} '
          f'{walls_kpa[1]:.3f} {walls_kpa[2]:.3f} kPa')
    results['whole'] = (err < TOL_WHOLE, f'whole-specimen average of in.hload differs from the exact-branch average '
                                         f'by {err:.3%}, {TOL_WHOLE:.0%} allowed')
    # out-of-balance: net contact force per particle against the mean contact force
    net = np.zeros((len(ids), 3))
    np.add.at(net, ia, F)
    np.add.at(net, ib, -F)
    np.add.at(net, wk, wF)
    net[:, 2] -= M * gravity
    mean_contact = np.concatenate([np.linalg.norm(F, axis=1), np.linalg.norm(wF, axis=1)]).mean()
    print(f'     mean out-of-balance force {np.linalg.norm(net, axis=1).mean():.4g} N = '
          f'{np.linalg.norm(net, axis=1).mean() / mean_contact:.3%} of the mean contact force')
    return results


GRAVITY = 9.81   # m/s2: in.hload's default `gravity`, passed to the run explicitly below


@pytest.fixture(scope='module')
def results(request, tmp_path_factory):
    """the checks of analyse() on the preparation run (or, with --analyse OUT, on an earlier run's folder)"""
    earlier = option(request.config, 'analyse')
    if earlier:
        return analyse(earlier, float(option(request.config, 'gravity') or GRAVITY))
    n = option(request.config, 'particles') or '2000'   # 2000 x36 fill the box at the test's porosity (in.hload refuses 1500)
    psd = option(request.config, 'psd') or 'toyoura_psd_x36'
    out = str(tmp_path_factory.mktemp('hload_specimen'))
    cmd = MPIEXEC + ['-np', '1', need(LMP, 'DSPILE_LMP'), '-in', os.path.join(SRC, 'inputs', 'in.hload'),
                     '-log', 'log.lammps', '-var', 'inputs', os.path.join(SRC, 'inputs'), '-var', 'out', out,
                     '-var', 'plates', 'rigid', '-var', 'N', n, '-var', 'psd', psd, '-var', 'd_end', '1e-5',
                     '-var', 'n_out', '1', '-var', 'n_vtk', '1', '-var', 'dump_contacts', '1',
                     '-var', 'gravity', repr(GRAVITY)]
    rc, text, seconds = run_guarded(cmd, out, GUARD)
    print(f'run: {seconds:.1f} s, output in {out}')
    assert rc == 0, f'preparation run did not end cleanly (exit {rc}):\n' + text[-3000:]
    return analyse(out, GRAVITY)


@pytest.mark.parametrize('check', ['dumps', 'sections', 'sphere_q1', 'sphere_mid', 'sphere_q3', 'whole'])
def test_specimen(results, check):
    assert check in results, f'{check} not checked: ' + results['dumps'][1]
    ok, message = results[check]
    assert ok, message
