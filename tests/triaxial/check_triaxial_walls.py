"""Small triaxial test between walls (inputs/in.triaxial_walls, 400 particles), checked by static equilibrium:
- the whole specimen's stress from its contacts (Love-Weber: particle-particle virial plus the particle-wall
  branches) equals the walls' stresses (force over the loaded area from the wall positions) at the end of the
  preparation and while it is sheared slowly: in equilibrium the sum over the particles of x_p (x) F_p vanishes,
  so the two are the same quantity computed two independent ways (areas, signs, wall positions, the contact law's
  forces on the walls);
- the lateral walls hold the 50 kPa confinement while the top wall moves (drained);
- the stress ratio rises above 2 (a dense frictional packing) and the specimen contracts first.
Both on 1 and on 2 MPI ranks (the walls' forces and positions are global sums over the ranks).
usage: python3 -m pytest check_triaxial_walls.py   (environment: DSPILE_LMP, DSPILE_MPIEXEC)
"""
import re

import pytest

from dspile_checks import (LMP, dense_strength_and_contraction, need, read_csv, run_lmp,
                          walls_confinement_deviation)

N = 400
EPS_END = 0.04
P_CONF_KPA = 50.0


@pytest.fixture(scope='module', params=[1, 2], ids=['np1', 'np2'])
def run(request, tmp_path_factory):
    """(screen output, rows of triaxial.csv) of one run on 1 or 2 ranks"""
    need(LMP, 'DSPILE_LMP')
    out = str(tmp_path_factory.mktemp(f'walls_np{request.param}'))
    text = run_lmp('in.triaxial_walls', out, ranks=request.param, N=N, eps_end=EPS_END, n_out=40, n_vtk=1)
    return text, read_csv(out + '/triaxial.csv')


def test_whole_specimen_stress_equals_the_walls_after_preparation(run):
    text, _ = run
    line = next(l for l in text.splitlines() if 'whole specimen from the contacts' in l)
    nums = [float(x) for x in re.findall(r'[-+]?\d+\.\d+(?:[eE][-+]?\d+)?', line)]
    walls, whole = nums[0:3], nums[3:6]
    print(line)
    assert all(abs(w - P_CONF_KPA) < 0.01 * P_CONF_KPA for w in walls), f'walls not at p_conf: {walls}'
    assert all(abs(a - b) < 0.02 * b for a, b in zip(whole, walls)), \
        f'whole-specimen stress {whole} kPa against the walls {walls} kPa (xx yy zz): not in equilibrium'


def test_whole_specimen_stress_equals_the_walls_while_sheared(run):
    _, rows = run
    worst = 0.0
    for r in rows[len(rows) // 10:]:
        for whole, wall in ((r['whole_xx_kPa'], r['wall_xx_kPa']), (r['whole_yy_kPa'], r['wall_yy_kPa']),
                            (r['whole_zz_kPa'], r['sigma1_kPa'])):
            worst = max(worst, abs(whole - wall) / wall)
    print(f'largest relative difference whole specimen / walls while sheared: {worst:.4f}')
    assert worst < 0.05, f'whole-specimen stress and wall stresses differ by {worst:.3f} (quasi-static shearing)'


def test_lateral_walls_hold_the_confinement(run):
    _, rows = run
    dev = walls_confinement_deviation(rows, P_CONF_KPA)
    assert dev < 0.05, f'lateral wall stress off 50 kPa by {100 * dev:.1f} %'


def test_dense_sand_strength_and_contraction(run):
    _, rows = run
    peak, first = dense_strength_and_contraction(rows)
    assert peak > 2.0 and first['eps_v_pct'] > 0.0, \
        f'peak stress ratio {peak:.3f} (need > 2), eps_v {first["eps_v_pct"]:.3f} % at {first["eps_a_pct"]:.2f} % (need contraction)'
