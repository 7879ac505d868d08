"""fix checkpoint (doc/fix_checkpoint.md, "Contact histories"): a checkpoint written between two reneighbourings
stores the particle contact histories as the step left them.

LIGGGHTS keeps the tangential springs of the particle contacts in the neighbour list and copies them into the
per-atom arrays that a restart file holds only when it reneighbours. A periodic lattice of 4096 overlapping
grains with scattered velocities (up to 0.03 m/s) (no damping, friction 0.3: the springs grow every step) reneighbours only at step 0
and every 1000 steps (neigh_modify every 1000 check no), so the checkpoint of step 100 lies between two
reneighbourings:
- uninterrupted: steps 0 to 120, a checkpoint every 100 steps, thermo every step (kinetic energy, the total force
  and torque magnitudes on the grains summed, to 17 digits);
- resumed: read_restart of that checkpoint, the same set-up, steps 100 to 120.
On 1 and on 2 ranks, the resumed rows must follow the uninterrupted ones to within round-off (1e-9 relative: the rebuilt neighbour
list adds the same forces in another order; measured 8e-14). A restart that kept the histories of step 0 (zero
springs) misses the tangential forces from its first step on: measured with the copy switched off, the torque sum
off by 100 %. The lattice is periodic, so the file also needs the grains that crossed a face since step 0 wrapped
back into the box (read_restart refuses them otherwise: "Did not assign all atoms correctly").
usage: python3 -m pytest check_checkpoint_history.py   (environment: DSPILE_LMP, DSPILE_MPIEXEC)
"""
import os

import pytest

from dspile_checks import HOOKE_GRAINS, LMP, MPIEXEC, need, run, thermo_lines

SETUP = """units si
atom_style sphere
atom_modify map array
boundary p p p
newton off
communicate single vel yes
{box}
{grains}neighbor 0.0005 bin
neigh_modify every 1000 delay 0 check no
fix nve all nve/sphere
compute f all property/atom fx fy fz tqx tqy tqz
variable fm atom sqrt(c_f[1]^2+c_f[2]^2+c_f[3]^2)
variable tm atom sqrt(c_f[4]^2+c_f[5]^2+c_f[6]^2)
compute fsum all reduce sum v_fm v_tm
thermo_style custom step ke c_fsum[1] c_fsum[2]
thermo 1
thermo_modify format float %.17g
"""
NEW_BOX = """region box block 0 0.04 0 0.04 0 0.04 units box
create_box 1 box
lattice sc 0.0025
create_atoms 1 box
set group all diameter 0.0026 density 2650
variable vx atom 0.03*sin(12345.6*x+789.1*y+23.4*z)
variable vy atom 0.03*sin(3456.7*x+12345.6*y+56.7*z)
variable vz atom 0.03*sin(567.8*x+89.1*y+12345.6*z)
velocity all set v_vx v_vy v_vz"""
UNINTERRUPTED = SETUP.format(box=NEW_BOX, grains=HOOKE_GRAINS) + "fix ck all checkpoint 100 ck/state\nrun 120\n"
RESUMED = SETUP.format(box="read_restart ck/state_100.restart", grains=HOOKE_GRAINS) + "run 20\n"


def lmp(folder, name, text, np):
    path = os.path.join(folder, name)
    open(path, 'w').write(text)
    rc, out, _ = run(MPIEXEC + ['-np', str(np), need(LMP, 'DSPILE_LMP'), '-in', path, '-log', 'none'], folder, 300.0)
    assert rc == 0, f'{name} failed (exit {rc}):\n' + out[-2000:]
    return {int(l.split()[0]): [float(x) for x in l.split()[1:]] for l in thermo_lines(out)}


@pytest.fixture(scope='module', params=[1, 2], ids=['1rank', '2ranks'])
def runs(request, tmp_path_factory):
    """both runs on 1 and on 2 ranks (on 2, each rank stores its own grains' histories)"""
    d = str(tmp_path_factory.mktemp('checkpoint_history'))
    os.makedirs(os.path.join(d, 'ck'))
    whole = lmp(d, 'in.whole', UNINTERRUPTED, request.param)
    resumed = lmp(d, 'in.resumed', RESUMED, request.param)
    return whole, resumed


def test_resumed_between_reneighbourings_follows_the_run(runs):
    whole, resumed = runs
    steps = range(100, 121)
    assert all(s in whole and s in resumed for s in steps), f'rows missing: {sorted(resumed)}'
    worst = max(abs(a - b) / abs(a) for s in steps for a, b in zip(whole[s], resumed[s]))
    print(f'steps 100-120, resumed against uninterrupted: largest relative difference {worst:.2e}')
    assert worst < 1e-9, f'the resumed run leaves the uninterrupted one by {worst:.3e} (relative)'


def test_the_springs_are_there_to_be_kept(runs):
    """what the check above is about exists: the grains' torques come from the tangential springs alone (no rolling
    resistance here), so their sum is zero at step 0, where every spring starts at zero, and is not at step 100"""
    whole, _ = runs
    torque0, torque100 = whole[0][2], whole[100][2]
    assert torque0 == 0.0, f'torque at step 0: {torque0}'
    assert torque100 > 1e-3 * whole[100][1] * 0.0013, \
        f'the tangential springs carry almost nothing at step 100 (torque sum {torque100} N m)'
