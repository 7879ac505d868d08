"""Restart of a coupled run: write_restart / read_restart with fix shell/couple, checked against the
same process continuing (bit for bit) and against stock LIGGGHTS' own restart behaviour (the reference).

One case, three partners: 324 grains (4 layers) fall onto a 20 x 20 mm plate (5 x 5 quads) between four
primitive side walls, 2 DEM ranks, N = 3000 steps, coupling every 10 steps.
  stock     no coupling: the plate is a fixed STL mesh (lmp on a stock input)
  mock      fix shell/couple with the mock spring structure (spawned)
  shellfe   fix shell/couple with shellfe in partner mode (spawned; clamped aluminium plate, linear static,
            interface_stiffness secant, motion extrapolate: the restart must carry the extrapolated face, the
            springs' anchor and the partner's previous face)
Each partner is run three ways:
  single    run N
  split     run N/2, write_restart, run N/2 in the same process
  restarted a fresh lmp process: read_restart of the split run's file, the same fixes re-created, run N/2
  restarted_mpmd (mock only) the same, with the mock started by mpirun next to lmp (MPMD launch) instead of
            spawned: a restart spawn -> MPMD
Checks:
  * restarted_mpmd = restarted, bit for bit (thermo and the forces the mock received);
  * restarted = split, bit for bit: thermo output (17 digits, incl. the coupling output f_cpl), the final particle
    dump, and (mock) the forces the structure received; this is what stock LIGGGHTS does (checked on `stock`),
    except the mesh stress module's totals f_base, which LIGGGHTS sums in its local element order (changed by
    read_restart): those agree to round-off (1e-12 of the grains' weight);
  * restarted against single: stock LIGGGHTS is not bit-identical across a run boundary (a second `run` sets up
    neighbour lists and contacts again); the largest difference of the plate load f_base[3] after N/2 relative to
    the grains' weight is measured on `stock` and printed for every partner; a coupled case must stay within
    RATIO times the stock value (the grains are chaotic: the same perturbation grows by orders of magnitude
    within the N/2 steps, so the value measured on stock only sets the scale, see doc/fix_shell_couple.md).
usage: python3 -m pytest run_restart_cases.py --mock MOCK_EXECUTABLE   (lmp, shellfe and mpiexec from DSPILE_LMP /
DSPILE_SHELLFE / DSPILE_MPIEXEC). A run that does not end within 180 s is a failure (a hang).
"""
import math
import shlex
import os

import pytest

from dspile_checks import (LMP, MPIEXEC, SHELLFE, SMALL_CONTACT_MODEL, SMALL_INPUT_HEAD, need, option,
                          run as run_guarded, thermo_lines)
GUARD = 180.0
N = 3000
NP = 2
RATIO = 10.0
WEIGHT = 324 * 2500 * 4 / 3 * math.pi * 0.0009 ** 3 * 9.81

HEAD = SMALL_INPUT_HEAD
CREATE = """region box block -0.001 0.021 -0.001 0.021 -0.005 0.03 units box
create_box 2 box
lattice sc 0.002 origin 0.25 0.25 0.5
region grains block 0.001 0.019 0.001 0.019 0.0009 0.0085 units box
create_atoms 1 region grains
set atom * diameter 0.0018 density 2500
displace_atoms all random 0.0001 0.0001 0.0001 15485863 units box
"""
TAIL = SMALL_CONTACT_MODEL + """timestep 2e-5
{couple}
fix base all mesh/surface/stress file {stl} type 2
fix wall all wall/gran model hooke/stiffness tangential history mesh n_meshes 1 meshes base
fix xlo all wall/gran model hooke/stiffness tangential history primitive type 2 xplane 0.0
fix xhi all wall/gran model hooke/stiffness tangential history primitive type 2 xplane 0.02
fix ylo all wall/gran model hooke/stiffness tangential history primitive type 2 yplane 0.0
fix yhi all wall/gran model hooke/stiffness tangential history primitive type 2 yplane 0.02
fix grav all gravity 9.81 vector 0 0 -1
fix nve all nve/sphere
thermo_style custom step atoms ke f_base[1] f_base[2] f_base[3] {cpl_columns}
thermo_modify format float %.17g
thermo 100
dump d all custom 500 dump.*.txt id x y z vx vy vz fx fy fz omegax omegay omegaz
dump_modify d sort id format "%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g"
"""
PLATES = """# 20 x 20 mm aluminium plate, mid-surface at z = -t/2 (contact face z = 0), edges clamped, sand above (+z)
material E 7e10 nu 0.3 thickness 5e-4 density 2700
plate A origin 0 0 -0.00025 axis_u 1 0 0 axis_v 0 1 0 size 0.02 0.02 divisions 5 5
fix A.u0 clamp
fix A.u1 clamp
fix A.v0 clamp
fix A.v1 clamp

analysis static linear steps 1
partner plate A sand_side 1
partner reaction A.u0
"""
MOCK_PLATE = '--k 1e4 --plate base 0 0 -0.0005 0.02 0 0 0 0.02 0 5 5 0.001 1'


def write_base_stl(path):
    # The fixed plate of the stock case: the mock's contact face (z = 0), the same 50 triangles.
    n, L = 5, 0.02
    with open(path, 'w') as f:
        f.write('solid base\n')
        for i in range(n):
            for j in range(n):
                p = [(L * (i + a) / n, L * (j + b) / n, 0.0) for a, b in ((0, 0), (1, 0), (1, 1), (0, 1))]
                for t in ((p[0], p[1], p[2]), (p[0], p[2], p[3])):
                    f.write(' facet normal 0 0 1\n  outer loop\n')
                    for v in t:
                        f.write('   vertex %.17g %.17g %.17g\n' % v)
                    f.write('  endloop\n endfacet\n')
        f.write('endsolid base\n')


def couple_line(partner, record, mock):
    if partner == 'stock':
        return '', 'base.stl', ''
    if partner == 'mock':
        args = MOCK_PLATE + f' --record {record}'
        return (f'fix cpl all shell/couple partner spawn {mock} args "{args}" every 10 timeout 60',
                'base.stl', 'f_cpl[1] f_cpl[2] f_cpl[3] f_cpl[4] f_cpl[7] f_cpl[8] f_cpl[9]')
    return (f'fix cpl all shell/couple partner spawn {SHELLFE} args "-in plates.in -partner" every 10 timeout 60 '
            'interface_stiffness secant 1 motion extrapolate meshes 1 base',
            'A.stl', 'f_cpl[1] f_cpl[2] f_cpl[3] f_cpl[4] f_cpl[7] f_cpl[8] f_cpl[9]')


def run(cmd, cwd):
    return run_guarded(cmd, cwd, GUARD)


def thermo_rows(text):
    return [line.split() for line in thermo_lines(text)]


def lmp_run(w, name, partner, body, tag, mock):
    couple, stl, cols = couple_line(partner, f'forces_{tag}.txt', mock)
    cmd = MPIEXEC + ['-np', str(NP), LMP, '-in', name, '-log', f'log.{tag}']
    if tag == 'restarted_mpmd':   # the same mock, started by mpirun next to lmp (MPMD) instead of spawned
        couple = 'fix cpl all shell/couple partner mpmd every 10 timeout 60'
        cmd += [':', '-np', '1', mock] + shlex.split(MOCK_PLATE) + ['--record', f'forces_{tag}.txt']
    text = HEAD + body.replace('{TAIL}', TAIL.format(couple=couple, stl=stl, cpl_columns=cols))
    open(os.path.join(w, name), 'w').write(text)
    rc, out, t = run(cmd, w)
    assert rc == 0, f'{partner}: {tag} run failed (exit {rc}):\n' + out[-2500:]
    return out, t


def load_dump(path):
    rows = [l.split() for l in open(path).read().splitlines()[9:]]
    return {int(r[0]): [float(x) for x in r[1:]] for r in rows}


def load_diff(rows_a, rows_b, col):
    a = {int(r[0]): float(r[col]) for r in rows_a if int(r[0]) > N // 2}
    b = {int(r[0]): float(r[col]) for r in rows_b if int(r[0]) > N // 2}
    return max(abs(a[s] - b[s]) for s in a) / WEIGHT


def case(d, partner, mock):
    """the runs single, split, restarted (and restarted_mpmd for the mock) of one partner: tag -> (folder, thermo
    rows, output)"""
    results = {}
    # mock: also restarted under an MPMD launch, from the restart file of the spawned split run
    for tag in ('single', 'split', 'restarted') + (('restarted_mpmd',) if partner == 'mock' else ()):
        w = os.path.join(d, partner, tag)
        os.makedirs(w)
        if partner == 'stock':
            write_base_stl(os.path.join(w, 'base.stl'))
        if partner == 'shellfe':
            open(os.path.join(w, 'plates.in'), 'w').write(PLATES)
        if tag == 'single':
            body = CREATE + '{TAIL}' + f'run {N}\n'
        elif tag == 'split':
            body = CREATE + '{TAIL}' + f'run {N // 2}\nwrite_restart half.restart\nrun {N // 2}\n'
        else:
            src = os.path.join(d, partner, 'split', 'half.restart')
            assert os.path.exists(src), f'{partner}: restart file not written: {src}'
            os.symlink(src, os.path.join(w, 'half.restart'))
            body = 'read_restart half.restart\n{TAIL}' + f'run {N // 2}\n'
        out, t = lmp_run(w, 'in.case', partner, body, tag, mock)
        print(f'{partner} {tag}: {t:.1f} s')
        results[tag] = (w, thermo_rows(out), out)
    return results


def second_run(results):
    """the split run's second run: the rows the restarted run prints"""
    th_p, th_r = results['split'][1], results['restarted'][1]
    second = [r for r in th_p if int(r[0]) >= N // 2]
    return second[len(second) - len(th_r):]


def restarted_vs_single(results, partner):
    """the largest difference of the plate load f_base[3] after N/2, restarted against single, relative to the
    grains' weight"""
    (ws, th_s, _), (wr, th_r, _) = results['single'], results['restarted']
    a, b = load_dump(os.path.join(ws, f'dump.{N}.txt')), load_dump(os.path.join(wr, f'dump.{N}.txt'))
    dx = max(abs(a[i][c] - b[i][c]) for i in a for c in range(3)) if a.keys() == b.keys() else float('inf')
    dload = load_diff(th_s, th_r, 5)
    print(f'{partner}: restarted vs single: plate load f_base[3] max difference {dload:.3e} of the weight '
          f'({WEIGHT:.4g} N) after step {N // 2}; particle positions at step {N} max difference {dx:.3e} m')
    return dload


PARTNERS = ['stock', 'mock', 'shellfe']
# Columns 3-5 (f_base: the stress module's sums over the mesh elements) are summed in LIGGGHTS' local element
# order, which read_restart changes; stock LIGGGHTS shows the same round-off there, and prints 0 at the
# restarted run's setup (the module's totals are not in the restart file). All other columns: bit for bit.
BASE_COLS = (3, 4, 5)


@pytest.fixture(scope='module')
def partner_runs(request, tmp_path_factory):
    """partner_runs(partner): case() of that partner, run once on first use"""
    mock = option(request.config, 'mock', 'the mock structure executable')
    need(LMP, 'DSPILE_LMP')
    d = str(tmp_path_factory.mktemp('coupled_restart'))
    done = {}

    def get(partner):
        if partner == 'shellfe' and not SHELLFE:
            pytest.skip('DSPILE_SHELLFE is not set (shellfe not built)')
        if partner not in done:
            try:
                done[partner] = case(d, partner, mock)
            except AssertionError as e:   # a failed run fails every check of that partner, without running again
                done[partner] = e
        if isinstance(done[partner], AssertionError):
            pytest.fail(str(done[partner]), pytrace=False)
        return done[partner]
    return get


@pytest.mark.parametrize('partner', PARTNERS)
def test_restarted_thermo_equals_split(partner_runs, partner):
    results = partner_runs(partner)
    th_r, second = results['restarted'][1], second_run(results)
    exact = len(th_r) >= N // 200 and len(th_r) == len(second) and all(
        [a[k] for k in range(len(a)) if k not in BASE_COLS] == [b[k] for k in range(len(b)) if k not in BASE_COLS]
        for a, b in zip(th_r, second))
    assert exact, f'{partner}: restarted thermo != split thermo ({len(th_r)} rows; all columns but f_base)' \
        f'\nrestarted {th_r[-1:]}\nsplit     {second[-1:]}'


@pytest.mark.parametrize('partner', PARTNERS)
def test_f_base_restarted_equals_split_to_round_off(partner_runs, partner):
    results = partner_runs(partner)
    th_r, second = results['restarted'][1], second_run(results)
    base_diff = max(abs(float(a[k]) - float(b[k])) for a, b in zip(th_r[1:], second[1:]) for k in BASE_COLS) / WEIGHT
    print(f'{partner}: f_base restarted - split: max {base_diff:.2e} of the weight (round-off of the element order)')
    assert base_diff <= 1e-12, f'{partner}: f_base restarted - split {base_diff:.3e} of the weight, wanted <= 1e-12'


@pytest.mark.parametrize('partner', PARTNERS)
def test_restarted_final_particles_equal_split(partner_runs, partner):
    results = partner_runs(partner)
    wp, wr = results['split'][0], results['restarted'][0]
    same_dump = open(os.path.join(wr, f'dump.{N}.txt')).read() == open(os.path.join(wp, f'dump.{N}.txt')).read()
    assert same_dump, f'{partner}: restarted final particles (dump.{N}.txt) differ from split'


def test_mock_same_forces_after_restart(partner_runs):
    results = partner_runs('mock')
    wp, wr = results['split'][0], results['restarted'][0]
    rec_p = [l for l in open(os.path.join(wp, 'forces_split.txt')).read().splitlines() if int(l.split()[0]) > N // 2]
    rec_r = open(os.path.join(wr, 'forces_restarted.txt')).read().splitlines()
    assert len(rec_r) == N // 20 and rec_r == rec_p, \
        f'mock: the structure received other forces after the restart: {len(rec_r)} vs {len(rec_p)} exchanges'


def test_mock_restarted_mpmd_equals_spawned(partner_runs):
    results = partner_runs('mock')
    th_m = results['restarted_mpmd'][1]
    rec_m = open(os.path.join(results['restarted_mpmd'][0], 'forces_restarted_mpmd.txt')).read().splitlines()
    rec_r = open(os.path.join(results['restarted'][0], 'forces_restarted.txt')).read().splitlines()
    assert th_m == results['restarted'][1] and rec_m == rec_r and len(rec_m) == N // 20, \
        'mock: restarted under MPMD != restarted spawned (thermo and the forces the structure received)' \
        f'\nmpmd    {th_m[-1:]}\nspawned {results["restarted"][1][-1:]}; {len(rec_m)} vs {len(rec_r)} exchanges'


@pytest.mark.parametrize('partner', ['mock', 'shellfe'])
def test_restart_reported(partner_runs, partner):
    out_r = partner_runs(partner)['restarted'][2]
    assert 'restored the fix and the structure partner' in out_r, f'{partner}: restart not reported:\n' + out_r[-800:]


@pytest.mark.parametrize('partner', ['mock', 'shellfe'])
def test_restarted_vs_single_within_ratio_of_stock(partner_runs, partner):
    ref = restarted_vs_single(partner_runs('stock'), 'stock')
    got = restarted_vs_single(partner_runs(partner), partner)
    assert got <= RATIO * ref, \
        f'{partner}: restarted vs single {got:.3e} of the weight, more than {RATIO:g} x stock LIGGGHTS ({ref:.3e})'
