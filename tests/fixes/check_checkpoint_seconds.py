"""fix checkpoint ... seconds T (doc/fix_checkpoint.md): checkpoints by wall-clock time, on 2 MPI ranks; and
`fresh yes`, which deletes an earlier run's series of the same prefix.

A dense periodic lattice of 4096 overlapping grains runs 10000 steps, once with `seconds 0.3 poll 100` (and a step
period N beyond the run, so that only the clock triggers) and once without the fix:
- the run with checkpoints has exactly the run without's thermo lines (kinetic energy to 17 digits): a
  checkpoint written during the run does not perturb it;
- the checkpoints are written at poll steps (multiples of P), and their number agrees with the run's own loop
  time divided by T (within one either way, plus the checkpoints' own share of the time): rank 0's clock decides
  and every rank writes the same file;
- every checkpoint file named in the log exists and is whole (not a .tmp).
usage: python3 -m pytest check_checkpoint_seconds.py   (environment: DSPILE_LMP, DSPILE_MPIEXEC)
"""
import os
import re

import pytest

from dspile_checks import HOOKE_GRAINS, LMP, MPIEXEC, need, run, thermo_lines

T, POLL, STEPS = 0.3, 100, 10000
INPUT = """units si
atom_style sphere
atom_modify map array
boundary p p p
newton off
communicate single vel yes
region box block 0 0.04 0 0.04 0 0.04 units box
create_box 1 box
lattice sc 0.0025
create_atoms 1 box
set group all diameter 0.0026 density 2650
{grains}neighbor 0.0005 bin
fix nve all nve/sphere
thermo_style custom step ke
thermo 500
thermo_modify format float %.17g
{checkpoint}
run {steps}
"""


def lmp_run(d, checkpoint):
    os.makedirs(d)
    path = os.path.join(d, 'in.ck')
    open(path, 'w').write(INPUT.format(grains=HOOKE_GRAINS, checkpoint=checkpoint, steps=STEPS))
    rc, out, _ = run(MPIEXEC + ['-np', '2', need(LMP, 'DSPILE_LMP'), '-in', path, '-log', 'none'], d, 300.0)
    assert rc == 0, f'run failed (exit {rc}):\n' + out[-2000:]
    return out


@pytest.fixture(scope='module')
def runs(tmp_path_factory):
    top = str(tmp_path_factory.mktemp('checkpoint_seconds'))
    d = os.path.join(top, 'with')
    timed = lmp_run(d, f'fix c all checkpoint 100000000 {d}/ck seconds {T} poll {POLL} keep 1000')
    plain = lmp_run(os.path.join(top, 'without'), '')
    return timed, plain, d


def test_checkpoints_do_not_change_the_run(runs):
    timed, plain, _ = runs
    a, b = thermo_lines(timed), thermo_lines(plain)
    assert len(a) == STEPS // 500 + 1 and a == b, f'{len(a)} thermo lines; with / without checkpoints differ'


def test_written_by_the_clock_at_poll_steps(runs):
    timed, _, d = runs
    steps = [int(s) for s in re.findall(r'^checkpoint: step (\d+) written', timed, re.M)]
    loop = float(re.search(r'^Loop time of ([0-9.eE+-]+)', timed, re.M).group(1))
    print(f'{len(steps)} checkpoints in a loop time of {loop:.2f} s (T = {T} s): steps {steps}')
    assert steps and all(s % POLL == 0 for s in steps) and steps == sorted(set(steps)), steps
    # each interval is T plus up to one poll period of stepping, so the count lies between loop / (T + poll time)
    # - 1 and loop / T + 1
    poll_time = loop / STEPS * POLL
    assert loop / (T + poll_time) - 1 <= len(steps) <= loop / T + 1, \
        f'{len(steps)} checkpoints for {loop:.2f} s at T = {T} s (poll period {poll_time:.3f} s)'
    missing = [s for s in steps if not os.path.isfile(os.path.join(d, f'ck_{s}.restart'))]
    leftovers = [f for f in os.listdir(d) if f.endswith('.tmp')]
    assert not missing and not leftovers, f'missing checkpoint files {missing}, .tmp left {leftovers}'


@pytest.mark.parametrize('fresh', ['yes', 'no'])
def test_fresh_deletes_an_earlier_series(tmp_path, fresh):
    """fix checkpoint ... fresh yes: the PREFIX_<step>.restart files already in the folder (an earlier run's, and
    the .tmp of an unfinished write) are deleted when the fix is made; other files stay. fresh no keeps them."""
    d = str(tmp_path / 'run')
    ck = os.path.join(d, 'ck')
    os.makedirs(ck)
    series = ['ck_5.restart', 'ck_999999.restart', 'ck_7.restart.tmp']
    others = ['ck_x.restart', 'other_3.restart', 'ck_5.restart.old', 'ck.restart']
    for f in series + others:
        open(os.path.join(ck, f), 'w').write('earlier run')
    path = os.path.join(d, 'in.ck')
    open(path, 'w').write(INPUT.format(grains=HOOKE_GRAINS, checkpoint=f'fix c all checkpoint 100000000 {ck}/ck fresh {fresh}', steps=10))
    rc, out, _ = run(MPIEXEC + ['-np', '2', need(LMP, 'DSPILE_LMP'), '-in', path, '-log', 'none'], d, 300.0)
    assert rc == 0, f'run failed (exit {rc}):\n' + out[-2000:]
    left = sorted(os.listdir(ck))
    assert left == sorted(others if fresh == 'yes' else series + others), f'fresh {fresh}: left {left}'
