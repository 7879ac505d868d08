"""rrlinear on 1 and 2 MPI ranks: the same thermo output (kinetic and rotational energy, force on the plate).

Contacts (and their shear and rolling history) cross processor boundaries on 2 ranks; the dynamics before the bed
starts to buckle is not chaotic over these 20000 steps, so both runs must agree to near round-off.
Also checks the run is not trivial: the balls touch the plate and rotate at the end.
usage: python3 -m pytest check_ranks.py   (data/in.settle_on_plate; environment: DSPILE_LMP, DSPILE_MPIEXEC)
"""
import os
import subprocess

import pytest

from dspile_checks import LMP, MPIEXEC, need

DATADIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'data')
INPUT = os.path.join(DATADIR, 'in.settle_on_plate')


def thermo(np_, inp, datadir):
    cmd = MPIEXEC + ['-np', str(np_), need(LMP, 'DSPILE_LMP'), '-in', inp, '-var', 'datadir', datadir, '-log', 'none']
    r = subprocess.run(cmd, capture_output=True)
    assert r.returncode == 0, f'{" ".join(cmd)} failed (exit {r.returncode}):\n' + r.stderr.decode(errors='replace')[-2000:]
    rows, on = [], False
    for line in r.stdout.decode(errors='replace').splitlines():
        f = line.split()
        if f and f[0] == 'Step':
            on = True
            continue
        if on and f and f[0].isdigit():
            rows.append([float(x) for x in f])
        elif on and f and f[0] == 'Loop':
            on = False
    return rows


@pytest.fixture(scope='module')
def runs():
    one, two = thermo(1, INPUT, DATADIR), thermo(2, INPUT, DATADIR)
    assert len(one) == len(two) and len(one) >= 5, \
        f'thermo rows {len(one)} (1 rank) vs {len(two)} (2 ranks): wanted the same number, at least 5'
    return one, two


def test_1_and_2_ranks_agree(runs):
    one, two = runs
    worst = 0.0
    for a, b in zip(one, two):
        for x, y in zip(a[2:], b[2:]):
            scale = max(abs(x), abs(y), 1e-300)
            worst = max(worst, abs(x - y) / scale if scale > 1e-30 else 0.0)
    last = one[-1]
    print(f'steps {int(last[0])}: ke {last[2]:.6e} J, rotational ke {last[3]:.6e} J, plate fz {last[4]:.6e} N; '
          f'max relative 1-vs-2-rank difference {worst:.2e}')
    assert worst < 1e-7, f'1 and 2 ranks differ by {worst:.2e} (relative), wanted below 1e-7'


def test_balls_rotate_and_press_on_plate(runs):
    last = runs[0][-1]
    assert last[3] > 0.0 and last[4] < 0.0, \
        f'at the end: rotational ke {last[3]:.6e} (wanted > 0), plate fz {last[4]:.6e} (wanted < 0)'
