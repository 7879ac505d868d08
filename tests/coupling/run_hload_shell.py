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
  * force balance on the sand in X at every output row: its forces on the plates, the Y walls, the top wall and
    the base sum to the local damping force on it (fix damping/local's total) within TOL_BALANCE of the sand's
    force on one plate (the rest is the sand's inertia);
  * the load (head reaction in X) rises with the head displacement (least-squares slope > 0, last third above
    the first third);
  * particles next to the two plates move in opposite vertical directions: checked if the mean vertical
    displacements of the two groups are above their scatter, else reported as not yet visible.

usage: python3 -m pytest run_hload_shell.py [--particles N (1000)] [--d-end m (0.003)] [--dem-ranks n (2)]
       (lmp, shellfe, mpiexec, sources from the DSPILE_* environment)
"""
import math
import os
import re

import pytest

from dspile_checks import HLOAD_TEST_SETUP, LMP, SHELLFE, SRC, MPIEXEC, csv_columns, need, option, \
    run as run_guarded, vtk_array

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


@pytest.fixture(scope='module')
def run(request, tmp_path_factory):
    """the coupled run: output folder, screen output, its size (N, d_end [m], DEM ranks)"""
    n = option(request.config, 'particles') or '1000'
    d_end = float(option(request.config, 'd_end') or 0.003)
    np = option(request.config, 'dem_ranks') or '2'
    out = str(tmp_path_factory.mktemp('hload_shell'))
    cmd = MPIEXEC + ['-np', np, need(LMP, 'DSPILE_LMP'), '-in', os.path.join(SRC, 'inputs', 'in.hload'),
                     '-log', 'log.lammps', '-var', 'inputs', os.path.join(SRC, 'inputs'), '-var', 'out', out,
                     '-var', 'plates', 'shell', '-var', 'N', n, '-var', 'psd', 'toyoura_psd_x36',
                     '-var', 'd_end', repr(d_end), '-var', 'n_out', str(ROWS), '-var', 'n_vtk', str(ROWS),
                     '-var', 'shellfe', need(SHELLFE, 'DSPILE_SHELLFE')] + HLOAD_TEST_SETUP
    rc, text, seconds = run_guarded(cmd, out, GUARD)
    print(f'run: {seconds:.1f} s, output in {out}')
    assert rc == 0, f'coupled run did not end cleanly (exit {rc}):\n' + text[-3000:]
    m = re.findall(r'horizontal loading done: head displacement (\S+) mm, load (\S+) N', text)
    print(f'{m[-1] if m else "no final line"}')
    return out, text, d_end


@pytest.fixture(scope='module')
def plates(run):
    """plate geometry from the shellfe input the run wrote: the pressure-loaded area and the x of each plate, the
    plate thickness"""
    plates_in = open(os.path.join(run[0], 'plates.in')).read()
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
    print(f'pressure-loaded plate area: {area}')
    return area, x_mid, float(re.search(r'thickness (\S+)', plates_in).group(1))


@pytest.fixture(scope='module')
def balance(run, plates):
    """at every common output step of LIGGGHTS and shellfe: (d [mm], load_N, head reactions, residual), and the
    largest sand force on one plate"""
    out = run[0]
    area = plates[0]
    hdr, load = csv_columns(os.path.join(out, 'load_displacement.csv'))
    c = {n: i for i, n in enumerate(hdr)}
    rhdr, reac = csv_columns(os.path.join(out, 'plates_reactions.csv'))
    rc_ = {n: i for i, n in enumerate(rhdr)}
    by_disp = {round(r[c['head_disp_mm']], 6): r for r in load}
    common, sand_scale = [], 0.0
    for q in reac[1:]:
        d_mm = round(1000.0 * V_HEAD * q[rc_['time']], 6)
        if d_mm not in by_disp:
            continue
        r = by_disp[d_mm]
        sand = r[c['sand_on_left_plate_x_N']] + r[c['sand_on_right_plate_x_N']]
        pressure = P_CONF * area['plate_left'] - P_CONF * area['plate_right']
        reactions = (q[rc_['plate_left.u0:Fx']] + q[rc_['plate_right.u0:Fx']] + q[rc_['plate_left.u1:Fx']] +
                     q[rc_['plate_right.u1:Fx']])
        head = q[rc_['plate_left.u1:Fx']] + q[rc_['plate_right.u1:Fx']]
        residual = sand + pressure + reactions
        sand_scale = max(sand_scale, abs(r[c['sand_on_left_plate_x_N']]))
        common.append((d_mm, r[c['load_N']], head, residual))
        print(f'd = {d_mm:.3f} mm: sand {sand:+.3f} N, pressure {pressure:+.3f} N, reactions {reactions:+.3f} N, '
              f'residual {residual:+.3f} N')
    return common, sand_scale


def test_common_output_steps(balance):
    assert len(balance[0]) >= 3, f'{len(balance[0])} common output steps of LIGGGHTS and shellfe, wanted at least 3'


def test_load_is_the_head_reactions(balance):
    wrong = [f'load_N at {d} mm is not the head reactions ({load} vs {head})' for d, load, head, _ in balance[0]
             if not abs(head - load) <= 1e-8 * max(1.0, abs(head))]
    assert not wrong, '; '.join(wrong)


def test_start_up_residual_below_a_tenth_of_the_sand_force(balance):
    # The first common output (10 exchanges after the rigid walls were replaced by the pressure-loaded shells)
    # carries the start-up transient (the sand force changes fast while the plates settle: 29 N in a measured
    # 2-rank run); reported, and bounded by the sand force itself, the later ones are checked at TOL_BALANCE.
    common, sand_scale = balance
    assert common, 'no common output step'
    first_residual = common[0][3]
    print(f'first output (start-up): residual {first_residual:+.3f} N')
    assert abs(first_residual) < 0.1 * sand_scale, \
        f'start-up residual {first_residual:.3f} N, a tenth of the sand force {sand_scale:.1f} N allowed'


def test_force_balance_on_the_plates(balance):
    common, sand_scale = balance
    worst = max((abs(c[3]) for c in common[1:]), default=0.0)
    print(f'worst balance residual {worst:.3f} N = {worst / max(sand_scale, 1e-300):.2%} of {sand_scale:.1f} N')
    assert len(common) >= 3 and worst < TOL_BALANCE * sand_scale, \
        f'force balance on the plates: worst {worst:.3f} N, more than {TOL_BALANCE:.0%} of the sand force ' \
        f'{sand_scale:.1f} N on one plate'


def test_force_balance_on_the_sand(run):
    # Newton on the sand in X: its forces on the plates, the Y walls, the top wall and the base (LIGGGHTS' mesh
    # stress totals) sum to the local damping force on it (fix damping/local's total), up to the sand's inertia.
    # The walls carry a large share of the load (their friction), so a wall force counted wrongly, twice or not
    # at all, breaks the sum by far more than the tolerance.
    hdr, rows = csv_columns(os.path.join(run[0], 'load_displacement.csv'))
    c = {n: i for i, n in enumerate(hdr)}
    bodies = ('sand_on_left_plate_x_N', 'sand_on_right_plate_x_N', 'sand_on_y_walls_x_N', 'sand_on_top_x_N',
              'sand_on_base_x_N')
    scale = max(abs(r[c['sand_on_left_plate_x_N']]) for r in rows)
    worst, walls = 0.0, 0.0
    for r in rows[1:]:
        on_bodies = sum(r[c[b]] for b in bodies)
        residual = on_bodies - r[c['damping_on_sand_x_N']]
        worst = max(worst, abs(residual))
        walls = max(walls, abs(r[c['sand_on_y_walls_x_N']] + r[c['sand_on_top_x_N']] + r[c['sand_on_base_x_N']]))
        print(f'd = {r[c["head_disp_mm"]]:.3f} mm: on the bodies {on_bodies:+.3f} N, damping '
              f'{r[c["damping_on_sand_x_N"]]:+.3f} N, residual (inertia) {residual:+.3f} N')
    print(f'worst residual {worst:.3f} N = {worst / scale:.2%} of the sand force {scale:.1f} N on one plate; '
          f'the walls and the base carry up to {walls:.1f} N')
    assert len(rows) >= 3 and worst < TOL_BALANCE * scale, \
        f'force balance on the sand in X: worst residual {worst:.3f} N, more than {TOL_BALANCE:.0%} of the sand ' \
        f'force {scale:.1f} N on one plate'


def test_load_rises_with_head_displacement(run):
    hdr, load = csv_columns(os.path.join(run[0], 'load_displacement.csv'))
    c = {n: i for i, n in enumerate(hdr)}
    d = [r[c['head_disp_mm']] for r in load]
    f = [r[c['load_N']] for r in load]
    n = len(d)
    md, mf = sum(d) / n, sum(f) / n
    slope = sum((x - md) * (y - mf) for x, y in zip(d, f)) / sum((x - md) ** 2 for x in d)
    third = max(1, n // 3)
    first, last = sum(f[:third]) / third, sum(f[-third:]) / third
    print(f'load: {f[0]:.2f} N at {d[0]:.2f} mm, {f[-1]:.2f} N at {d[-1]:.2f} mm; slope {slope:.2f} N/mm; '
          f'first third {first:.2f} N, last third {last:.2f} N')
    assert slope > 0 and last > first, f'load does not rise with the head displacement: slope {slope}, {first} -> {last}'


def test_particles_next_to_plates_move_oppositely(run, plates):
    out, _, d_end = run
    _, x_mid, t_plate = plates
    snaps = sorted((int(re.findall(r'(\d+)', f)[-1]), f) for f in os.listdir(out)
                   if f.startswith('particles_') and f.endswith('.vtp') and 'boundingBox' not in f)
    p0, p1 = vtp_points(os.path.join(out, snaps[0][1])), vtp_points(os.path.join(out, snaps[-1][1]))
    x_left, x_right = x_mid['plate_left'] + 0.5 * t_plate, x_mid['plate_right'] - 0.5 * t_plate
    near = 0.004  # m: particles within 4 mm (about two mean diameters at scale 36) of a plate's contact face
    groups = {}
    # (particles that escaped the specimen during the preparation, outside the plates, are left out)
    for side, sel in (('left', lambda x: x_left < x < x_left + near), ('right', lambda x: x_right - near < x < x_right)):
        dz = [p1[i][2] - p0[i][2] for i in p0 if i in p1 and sel(p0[i][0]) and 0.0 < p0[i][2] < H_SAND]
        mean = sum(dz) / len(dz)
        sem = math.sqrt(sum((v - mean) ** 2 for v in dz) / max(len(dz) - 1, 1) / len(dz))
        groups[side] = (mean, sem, len(dz))
        print(f'particles next to the {side} plate: {len(dz)}, mean vertical displacement {mean * 1e3:+.4f} mm '
              f'(standard error {sem * 1e3:.4f} mm)')
    (ml, sl, _), (mr, sr, _) = groups['left'], groups['right']
    if not (abs(ml) > 2 * sl and abs(mr) > 2 * sr):
        pytest.skip(f'not checked: the vertical motion next to the plates is not above its scatter at {d_end * 1e3:g} mm')
    assert ml * mr < 0, f'particles next to the two plates move the same way: left {ml:+.3e} m, right {mr:+.3e} m'
