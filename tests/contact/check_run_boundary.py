"""A `run` boundary keeps the contact histories: two spheres in a sliding, rolling contact (rrlinear with its
shear spring and rolling moment, data/in.run_boundary), the second also resting on a mesh plate that its spin
shears, stepped as one run of 2N steps and as two runs of N, with the horizontal loading test's neighbour settings
(inputs/include/hload_neighbor.in). The force and the torque on the second sphere and the plate's shear force at
every step must be the same to all digits: the contact is the same contact, and LIGGGHTS' run
set-up recomputes the forces of the step it starts from without adding a history increment (shearupdate off; the
rrlinear rolling moment follows it since 2026-12-22, before which it added a second rolling increment at every
run's set-up).

The check can fail: with a single neigh_modify that changes `one` / `page` (as in.hload had it until 2026-12-22),
LIGGGHTS 3.8 makes new, empty neighbour lists at every run's init (doc/checkpoints.md), and the contact's shear
and rolling history is lost at the boundary. That variant is run too and must differ, so that the check is shown
to see such a loss.
usage: python3 -m pytest check_run_boundary.py   (environment: DSPILE_LMP, DSPILE_SOURCE_DIR)
"""
import os
import subprocess

from dspile_checks import LMP, SRC, need

INPUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'data', 'in.run_boundary')
STEPS = 40


NEIGHBOR_IN = {'product': os.path.join(SRC, 'inputs', 'include', 'hload_neighbor.in'),
               'once': os.path.join(os.path.dirname(INPUT), 'neighbor_once.in')}


def rows(n1, n2, neigh):
    """step -> (fx, fy, fz, tqx, tqy, tqz) on sphere 2 and the plate's (fx, fy); the set-up row of the second run (its step repeated) is
    left out: it is printed before the second run's first step"""
    cmd = [need(LMP, 'DSPILE_LMP'), '-in', INPUT, '-log', 'none', '-var', 'inputs', os.path.join(SRC, 'inputs'),
           '-var', 'n1', str(n1), '-var', 'n2', str(n2), '-var', 'neigh_in', NEIGHBOR_IN[neigh],
           '-var', 'datadir', os.path.dirname(INPUT)]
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


def test_the_check_sees_a_lost_history():
    whole = rows(STEPS, 0, 'once')
    split = rows(STEPS // 2, STEPS // 2, 'once')
    d = largest_difference(whole, split)
    print(f'a single neigh_modify with page sizes: one run / two runs differ by {d:.3g}')
    assert d > 1e-6, \
        'with a single neigh_modify changing one/page the run boundary kept the contact history: this ' \
        'LIGGGHTS no longer has the defect hload_neighbor.in works around (see there), so this check cannot ' \
        'show that it would see one'
