#!/usr/bin/env python3
"""Small coupled horizontal loading test: `lmp -in inputs/in.hload -var plates shell` (1000 particles, the
Toyoura PSD scaled 36x) with shellfe spawned as the plates' solver, loaded to a few mm of head displacement.

Checks, from the run's own output files (load_displacement.csv of LIGGGHTS, plates_reactions.csv of shellfe, the
particle VTK snapshots):
  * force balance on the two plates in X at every common output step: sand on the left and right plates
    (LIGGGHTS' mesh stress totals) + air pressure resultants (+p A on the left plate, -p A on the right one, A =
    area of the plate's elements over the sand's height, exactly known) + the FE reactions (bottoms and heads; shellfe reports each node's own reaction,
    so the tied right head carries its share) = 0 within TOL_BALANCE of the sand's force on one plate; and the
    load written by in.hload equals the two head reactions. The residual is not
    round-off: the coupling is staggered (the FE solves with the forces of the exchange step plus the interface
    springs K (u - u_sent), which stand in for the change of the sand's force while the plate moves within the
    interval), so the balance holds to the sand-force change over one exchange interval, a small fraction of
    the total (measured: up to 4.2 N of the 739 N sand force on a plate, 2 DEM ranks, 3 mm, after the first output; anchoring the interface springs at
    the sent instead of the extrapolated state gave 111 N, an error this check is meant to catch);
  * the load (head reaction in X) rises with the head displacement (least-squares slope > 0, last third above
    the first third);
  * particles next to the two plates move in opposite vertical directions: checked if the mean vertical
    displacements of the two groups are above their scatter, else reported as not yet visible.

usage: run_hload_shell.py [N d_end_m DEM_ranks]   (lmp, shellfe, mpiexec, sources from the DSPILE_* environment)
"""
import math
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
from dspile_checks import HLOAD_TEST_SETUP, LMP, SHELLFE, SRC, MPIEXEC, arguments, check, csv_columns, exit_code, failures, run as run_guarded, vtk_array  # noqa: E402


ARGS = arguments(__doc__, ('n', {'nargs': '?', 'default': '1000', 'help': 'particles'}),
                 ('d_end', {'nargs': '?', 'type': float, 'default': 0.003, 'help': 'head displacement [m]'}),
                 ('np', {'nargs': '?', 'default': '2', 'help': 'DEM ranks'}))
N, D_END, NP = ARGS.n, ARGS.d_end, ARGS.np
V_HEAD, DT, P_CONF, COUPLE_EVERY = 0.05, 4.0e-6, 50000.0, 50   # in.hload / hload_plates_shell.in defaults
H_SAND = 0.16                                                 # m, in.hload H: the sand is below
ROWS = 30                                                     # output rows and plate snapshots
TOL_BALANCE = 0.01                                            # of the sand's force on one plate (measured 0.4 %)
GUARD = 600.0  # [s] a run that does not end by then hangs


def vtp_points(path):
    """id -> (x, y, z) from LIGGGHTS' custom/vtk dump, read by VTK's own reader."""
    xyz = vtk_array(path, 'Points')
    ids = [int(v) for v in vtk_array(path, 'id')]
    return {i: tuple(xyz[3 * k:3 * k + 3]) for k, i in enumerate(ids)}


def main():
    out = tempfile.mkdtemp(prefix='hload_shell_')
    cmd = MPIEXEC + ['-np', NP, LMP, '-in', os.path.join(SRC, 'inputs', 'in.hload'), '-log', 'log.lammps',
                     '-var', 'inputs', os.path.join(SRC, 'inputs'), '-var', 'out', out, '-var', 'plates', 'shell',
                     '-var', 'N', N, '-var', 'psd', 'toyoura_psd_x36', '-var', 'd_end', repr(D_END),
                     '-var', 'n_out', str(ROWS), '-var', 'n_vtk', str(ROWS), '-var', 'shellfe', SHELLFE] + HLOAD_TEST_SETUP
    rc, text, seconds = run_guarded(cmd, out, GUARD)
    print(f'     run: {seconds:.1f} s, output in {out}')
    check('coupled run ends cleanly', rc == 0, text[-3000:])
    if rc != 0:
        return 1
    m = re.findall(r'horizontal loading done: head displacement (\S+) mm, load (\S+) N', text)
    print(f'     {m[-1] if m else "no final line"}')

    # plate geometry from the shellfe input the run wrote: area of each plate
    plates_in = open(os.path.join(out, 'plates.in')).read()
    # the air pressure acts on the element sets NAME_sand: the elements whose centroid lies between the box's z
    # limits (hload_plates_shell.in); the structured plate's rows (axis_u = +z) give that area exactly
    sizes = re.findall(r'^plate (\S+) origin (\S+) \S+ (\S+) .* size (\S+) (\S+) divisions (\S+) (\S+)',
                       plates_in, re.M)
    boxes = {name: (float(zlo), float(zhi)) for name, zlo, zhi in
             re.findall(r'^elemset (\S+)_sand box \S+ \S+ \S+ \S+ (\S+) (\S+)', plates_in, re.M)}
    area, x_mid = {}, {}
    for name, x, z0, lu, lv, nu, nv in sizes:
        zlo, zhi = boxes[name]
        du = float(lu) / int(nu)
        rows = sum(1 for i in range(int(nu)) if zlo - 1e-12 <= float(z0) + (i + 0.5) * du <= zhi + 1e-12)
        area[name] = rows * du * float(lv)
        x_mid[name] = float(x)
    print(f'     pressure-loaded plate area: {area}')

    hdr, load = csv_columns(os.path.join(out, 'load_displacement.csv'))
    c = {n: i for i, n in enumerate(hdr)}
    rhdr, reac = csv_columns(os.path.join(out, 'plates_reactions.csv'))
    rc_ = {n: i for i, n in enumerate(rhdr)}
    by_disp = {round(r[c['head_disp_mm']], 6): r for r in load}
    worst, n_common, sand_scale, first_residual = 0.0, 0, 0.0, None
    for q in reac[1:]:
        d_mm = round(1000.0 * V_HEAD * q[rc_['time']], 6)
        if d_mm not in by_disp:
            continue
        r = by_disp[d_mm]
        n_common += 1
        sand = r[c['sand_on_left_plate_x_N']] + r[c['sand_on_right_plate_x_N']]
        pressure = P_CONF * area['plate_left'] - P_CONF * area['plate_right']
        reactions = (q[rc_['plate_left.u0:Fx']] + q[rc_['plate_right.u0:Fx']] + q[rc_['plate_left.u1:Fx']] +
                     q[rc_['plate_right.u1:Fx']])
        head = q[rc_['plate_left.u1:Fx']] + q[rc_['plate_right.u1:Fx']]
        check_load = abs(head - r[c['load_N']]) <= 1e-8 * max(1.0, abs(head))
        if not check_load:
            failures.append(f'load_N at {d_mm} mm is not the head reactions ({r[c["load_N"]]} vs {head})')
        residual = sand + pressure + reactions
        sand_scale = max(sand_scale, abs(r[c['sand_on_left_plate_x_N']]))
        if first_residual is None:
            first_residual = residual  # start-up transient, see below
        else:
            worst = max(worst, abs(residual))
        print(f'     d = {d_mm:.3f} mm: sand {sand:+.3f} N, pressure {pressure:+.3f} N, reactions {reactions:+.3f} N, '
              f'residual {residual:+.3f} N')
    check('common output steps of LIGGGHTS and shellfe', n_common >= 3, f'{n_common}')
    # The first common output (10 exchanges after the rigid walls were replaced by the pressure-loaded shells)
    # carries the start-up transient (the sand force changes fast while the plates settle: 29 N in a measured
    # 2-rank run); reported, and bounded by the sand force itself, the later ones are checked at TOL_BALANCE.
    print(f'     first output (start-up): residual {first_residual:+.3f} N')
    check('start-up residual below a tenth of the sand force', abs(first_residual) < 0.1 * sand_scale,
          f'{first_residual:.3f} N')
    check(f'force balance on the plates within {TOL_BALANCE:.0%} of the sand force on one plate',
          n_common >= 3 and worst < TOL_BALANCE * sand_scale, f'worst {worst:.3f} N, sand {sand_scale:.1f} N')
    print(f'     worst balance residual {worst:.3f} N = {worst / max(sand_scale, 1e-300):.2%} of {sand_scale:.1f} N')

    d = [r[c['head_disp_mm']] for r in load]
    f = [r[c['load_N']] for r in load]
    n = len(d)
    md, mf = sum(d) / n, sum(f) / n
    slope = sum((x - md) * (y - mf) for x, y in zip(d, f)) / sum((x - md) ** 2 for x in d)
    third = max(1, n // 3)
    first, last = sum(f[:third]) / third, sum(f[-third:]) / third
    print(f'     load: {f[0]:.2f} N at {d[0]:.2f} mm, {f[-1]:.2f} N at {d[-1]:.2f} mm; slope {slope:.2f} N/mm; '
          f'first third {first:.2f} N, last third {last:.2f} N')
    check('load rises with the head displacement', slope > 0 and last > first, f'slope {slope}, {first} -> {last}')

    snaps = sorted((int(re.findall(r'(\d+)', f)[-1]), f) for f in os.listdir(out)
                   if f.startswith('particles_') and f.endswith('.vtp') and 'boundingBox' not in f)
    p0, p1 = vtp_points(os.path.join(out, snaps[0][1])), vtp_points(os.path.join(out, snaps[-1][1]))
    t_plate = float(re.search(r'thickness (\S+)', plates_in).group(1))
    x_left, x_right = x_mid['plate_left'] + 0.5 * t_plate, x_mid['plate_right'] - 0.5 * t_plate
    near = 0.004  # m: particles within 4 mm (about two mean diameters at scale 36) of a plate's contact face
    groups = {}
    # (particles that escaped the specimen during the preparation, outside the plates, are left out)
    for side, sel in (('left', lambda x: x_left < x < x_left + near), ('right', lambda x: x_right - near < x < x_right)):
        dz = [p1[i][2] - p0[i][2] for i in p0 if i in p1 and sel(p0[i][0]) and 0.0 < p0[i][2] < H_SAND]
        mean = sum(dz) / len(dz)
        sem = math.sqrt(sum((v - mean) ** 2 for v in dz) / max(len(dz) - 1, 1) / len(dz))
        groups[side] = (mean, sem, len(dz))
        print(f'     particles next to the {side} plate: {len(dz)}, mean vertical displacement {mean * 1e3:+.4f} mm '
              f'(standard error {sem * 1e3:.4f} mm)')
    (ml, sl, _), (mr, sr, _) = groups['left'], groups['right']
    if abs(ml) > 2 * sl and abs(mr) > 2 * sr:
        check('particles next to the two plates move in opposite vertical directions', ml * mr < 0,
              f'left {ml:+.3e} m, right {mr:+.3e} m')
    else:
        print(f'     not checked: the vertical motion next to the plates is not above its scatter at {D_END * 1e3:g} mm')
    print('PASS' if not failures else 'FAILED: ' + ', '.join(failures))
    return exit_code()


if __name__ == '__main__':
    sys.exit(main())
