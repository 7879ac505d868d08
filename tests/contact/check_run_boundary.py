"""A `run` boundary keeps the contact histories: two spheres in a sliding, rolling contact (data/in.run_boundary),
the second also resting on a mesh plate that its spin shears, stepped as one run of 2N steps and as two runs of N.
The force and the torque on the second sphere and the plate's shear force at every step must be the same to all
digits: the contact is the same contact, and LIGGGHTS' run set-up recomputes the forces of the step it starts from
without adding a shear increment (shearupdate off). The radii differ, so the pair's rolling spring loads, and
so does the plate contact's: rrlinear's rolling moment adds no increment at a set-up since 2026-12-22 (before, as
LIGGGHTS' epsd2 still does, it added one, which this check sees: 2.1e-5).

  * rrlinear with the horizontal loading test's neighbour settings (inputs/include/hload_neighbor.in);
  * rrlinear with a minimal single neigh_modify that changes `one` / `page`: LIGGGHTS 3.8 then makes new, empty
    neighbour lists at every run's init and loses the pair histories at the boundary
    (liggghts_src/models/neighbor_lists_kept.h), which in.hload did until 2026-12-22; the rrlinear model now keeps
    the lists;
  * LIGGGHTS' own hooke with shear history and that single neigh_modify must lose them: the defect is there in the
    library, and the check sees it.
usage: python3 -m pytest check_run_boundary.py   (environment: DSPILE_LMP, DSPILE_SOURCE_DIR)
"""
import os
import subprocess

from dspile_checks import LMP, SRC, need

INPUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'data', 'in.run_boundary')
STEPS = 40


NEIGHBOR_IN = {'product': os.path.join(SRC, 'inputs', 'include', 'hload_neighbor.in'),
               'once': os.path.join(os.path.dirname(INPUT), 'neighbor_once.in')}


LAW_IN = {law: os.path.join(os.path.dirname(INPUT), f'law_{law}.in') for law in ('rrlinear', 'hooke')}


def rows(n1, n2, neigh, law='rrlinear'):
    """step -> (fx, fy, fz, tqx, tqy, tqz) on sphere 2 and the plate's (fx, fy); the set-up row of the second run (its step repeated) is
    left out: it is printed before the second run's first step"""
    cmd = [need(LMP, 'DSPILE_LMP'), '-in', INPUT, '-log', 'none', '-var', 'inputs', os.path.join(SRC, 'inputs'),
           '-var', 'n1', str(n1), '-var', 'n2', str(n2), '-var', 'neigh_in', NEIGHBOR_IN[neigh],
           '-var', 'datadir', os.path.dirname(INPUT), '-var', 'law_in', LAW_IN[law]]
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, f'{" ".join(cmd)} failed (exit {r.returncode}):\n' + (r.stdout + r.stderr)[-2000:]
    out, on = {}, False
    for line in r.stdout.splitlines():
        f = line.split()
        if f[:1] == ['Step']:
            on = True
        elif on and f and f[0].isdigit() and len(f) == 9:
            out.setdefault(int(f[0]), tuple(float(x) for x in f[1:]))
        elif f[:1] == ['Loop']:
            on = False
    assert sorted(out) == list(range(STEPS + 1)), f'steps {sorted(out)}, wanted 0..{STEPS}'
    return out


def largest_difference(a, b):
    return max(abs(x - y) for s in a for x, y in zip(a[s], b[s]))


def test_run_boundary_keeps_the_contact():
    whole = rows(STEPS, 0, 'product')
    split = rows(STEPS // 2, STEPS // 2, 'product')
    last = whole[STEPS]
    print(f'step {STEPS}: force on sphere 2 {last[:3]} N, torque {last[3:6]} N m, shear on the plate {last[6:]} N; '
          f'largest difference one run / two runs {largest_difference(whole, split):.3g}')
    assert abs(last[2]) > 1e-4 and max(abs(t) for t in last[3:6]) > 1e-9 and max(abs(t) for t in last[6:]) > 1e-7, \
        f'the contacts carry no shear force, torque or wall shear at the end: {last}'
    assert split == whole, \
        f'two runs of {STEPS // 2} steps are not one run of {STEPS}: largest difference ' \
        f'{largest_difference(whole, split):.3g} (force N, torque N m)'


def test_rrlinear_keeps_the_lists_after_a_single_neigh_modify():
    whole = rows(STEPS, 0, 'once')
    split = rows(STEPS // 2, STEPS // 2, 'once')
    assert split == whole, \
        f'rrlinear after a single neigh_modify changing one/page: two runs of {STEPS // 2} steps are not one run of ' \
        f'{STEPS}: largest difference {largest_difference(whole, split):.3g} (the lists were rebuilt empty)'


def test_the_check_sees_a_lost_history():
    whole = rows(STEPS, 0, 'once', 'hooke')
    split = rows(STEPS // 2, STEPS // 2, 'once', 'hooke')
    d = largest_difference(whole, split)
    print(f'LIGGGHTS hooke after a single neigh_modify with page sizes: one run / two runs differ by {d:.3g}')
    assert d > 1e-6, \
        'LIGGGHTS\' hooke after a single neigh_modify changing one/page kept the contact history through the run ' \
        'boundary: this LIGGGHTS no longer has the defect neighbor_lists_kept.h works around, so this check ' \
        'cannot show that it would see one'
