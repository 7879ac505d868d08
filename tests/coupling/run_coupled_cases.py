"""Coupled runs of lmp with the mock structure executable (spawned and MPMD), checked from outside.

Cases:
  spawn_vs_mpmd   49 particles (one layer) settle on a spring plate (2 DEM ranks, 1 structure rank); the spawned and the MPMD
                  launch give bit-identical thermo output and identical forces seen by the structure; the sent force
                  balances the grains' weight; 1 DEM rank agrees with 2 within 1 % of the weight.
  spawn_full      lmp takes every core and the spawned partner still gets placed (no oversubscription setting).
  no_session      MPMD, the DEM input ends without a fix shell/couple: the waiting structure (the mock waiting for
                  Hello; shellfe -partner without -in waiting for its input) is told so and stops with an ERROR
                  naming the reason; nothing hangs. A structure started with its own input that is sent one
                  refuses it at the handshake.
  mesh_refused    the input expects another node count: both sides stop at the handshake with an ERROR naming it.
  stale_stl       the mesh fix reads a contact-face file of another mesh: refused before the first step.
  partner_abort   the structure aborts at step 20: the DEM side's ERROR quotes the reason and the step.
  partner_hangs   the structure never answers at step 20: the DEM side stops with a timeout ERROR naming the step.
                  After either failure the log keeps its thermo rows of steps 0 and 10 and the ERROR, the dump its
                  frames 0 and 10, the fix print file its line of step 10.
  partner_dies    the structure process exits at step 20 without a word: the run ends with a non-zero status.
  partner_nan     the structure answers a NaN position at step 20: the DEM side stops with an ERROR naming the value,
                  the FE node and the step, the structure ends on the DEM side's Abort; the dump, the fix print
                  file and the last restart file written before (step 10) are intact, and that restart file
                  continues a coupled run.

usage: python3 -m pytest run_coupled_cases.py --mock MOCK_EXECUTABLE   (lmp and mpiexec from DSPILE_LMP /
DSPILE_MPIEXEC). A case that does not end within 120 s is a failure (a hang), not a timing assertion.
"""
import os
import shlex

import pytest

from dspile_checks import (LMP, MPIEXEC, SHELLFE, SMALL_CONTACT_MODEL, SMALL_INPUT_HEAD, need, option, run as run_guarded,
                          thermo_lines)
PLATE = '--plate base 0.002 0.002 -0.0005 0.016 0 0 0 0.016 0 4 4 0.001 1'
GUARD = 120.0  # [s] a run that does not end by then hangs

INPUT = SMALL_INPUT_HEAD + """region box block 0 0.02 0 0.02 -0.005 0.02 units box
create_box 2 box
""" + SMALL_CONTACT_MODEL + """timestep 2e-5
fix cpl all shell/couple {partner} every 10 timeout {timeout} {extra}
fix base all mesh/surface/stress file {stl} type 2
fix wall all wall/gran model hooke/stiffness tangential history mesh n_meshes 1 meshes base
lattice sc 0.002 origin 0.25 0.25 0.5
region grains block 0.003 0.017 0.003 0.017 0.0009 0.0015 units box
create_atoms 1 region grains
set atom * diameter 0.002 density 2500
fix grav all gravity 9.81 vector 0 0 -1
fix nve all nve/sphere
thermo_style custom step atoms ke f_cpl[1] f_cpl[2] f_cpl[3] f_cpl[4] f_cpl[5] f_cpl[7] f_cpl[8] f_cpl[9] f_base[3]
thermo_modify format float %.17g
thermo 250
{average}
run {steps}
{report}
"""


def write_input(d, name, partner, extra='', timeout=30, steps=2500, stl='base.stl'):
    path = os.path.join(d, name)
    # Mean sent vertical force over the last 50 exchanges of the run.
    average = f'fix avg all ave/time 10 50 {steps} f_cpl[3]' if steps >= 500 else ''
    report = 'variable meanfz equal f_avg\nprint "MEANFZ ${meanfz}"' if average else ''
    open(path, 'w').write(INPUT.format(partner=partner, extra=extra, timeout=timeout, steps=steps, stl=stl,
                                       average=average, report=report))
    return path


def run(cmd, cwd, env=None):
    return run_guarded(cmd, cwd, GUARD, env)


def spawn_cmd(d, inp, np=2):
    return MPIEXEC + ['-np', str(np), LMP, '-in', inp]


@pytest.fixture(scope='module')
def mock(request):
    need(LMP, 'DSPILE_LMP')
    return option(request.config, 'mock', 'the mock structure executable')


@pytest.fixture(scope='module')
def work(tmp_path_factory):
    return str(tmp_path_factory.mktemp('coupled_cases'))


def spawn_partner(mock, args):
    return f'partner spawn {mock} args "{args}"'


def case_dir(work, name):
    c = os.path.join(work, name)
    os.makedirs(c)
    return c


# Nodes much stiffer than the contacts (1e4 vs 100 N/m): the staggered quasi-static exchange is stable.
MOCK_ARGS = f'--k 1e4 {PLATE}'
# The grains weigh on the plate: 49 particles of 2 mm at 2500 kg/m3.
WEIGHT = 49 * 2500 * 4 / 3 * 3.141592653589793 * 1e-9 * 9.81   # [N]


def mean_fz(out):
    """the mean sent vertical force over the last 50 exchanges (printed MEANFZ lines)"""
    return [float(l.split()[1]) for l in out.splitlines() if l.startswith('MEANFZ')]


@pytest.fixture(scope='module')
def spawn_vs_mpmd(mock, work):
    """49 grains settle on the spring plate, 2 DEM ranks, the mock spawned and MPMD: for each launch (exit code,
    output, folder)"""
    s, m = case_dir(work, 'spawn'), case_dir(work, 'mpmd')
    inp_s = write_input(s, 'in.spawn', spawn_partner(mock, MOCK_ARGS + ' --record forces.txt'))
    rc_s, out_s, t_s = run(spawn_cmd(s, inp_s), s)
    inp_m = write_input(m, 'in.mpmd', 'partner mpmd')
    rc_m, out_m, t_m = run(MPIEXEC + ['-np', '2', LMP, '-in', inp_m, ':', '-np', '1', mock] + shlex.split(MOCK_ARGS) +
                           ['--record', 'forces.txt'], m)
    print(f'spawn {t_s:.1f} s, mpmd {t_m:.1f} s')
    return {'spawn': (rc_s, out_s, s), 'mpmd': (rc_m, out_m, m)}


@pytest.fixture(scope='module')
def settled(spawn_vs_mpmd):
    """both launches ended cleanly: their thermo lines and the forces the structure recorded"""
    for k, (rc, out, _) in spawn_vs_mpmd.items():
        assert rc == 0, f'{k} run failed (exit {rc}):\n' + out[-1500:]
    (_, out_s, s), (_, out_m, m) = spawn_vs_mpmd['spawn'], spawn_vs_mpmd['mpmd']
    th_s, th_m = thermo_lines(out_s), thermo_lines(out_m)
    rec_s = open(os.path.join(s, 'forces.txt')).read().splitlines()
    rec_m = open(os.path.join(m, 'forces.txt')).read().splitlines()
    print(f'{len(th_s)} thermo lines, {len(rec_s)} exchanges; last thermo line: ' + th_s[-1])
    return th_s, th_m, rec_s, rec_m, out_s


@pytest.mark.parametrize('launch', ['spawn', 'mpmd'])
def test_run_ends_cleanly(spawn_vs_mpmd, launch):
    rc, out, _ = spawn_vs_mpmd[launch]
    assert rc == 0, f'{launch} run failed (exit {rc}):\n' + out[-1500:]


def test_spawn_and_mpmd_thermo_identical(settled):
    th_s, th_m = settled[:2]
    assert len(th_s) == 11 and th_s == th_m, f'{len(th_s)} thermo lines (11 wanted)\nspawn: {th_s[-2:]}\nmpmd:  {th_m[-2:]}'


def test_structure_saw_identical_forces(settled):
    rec_s, rec_m = settled[2:4]
    assert len(rec_s) == 250 and rec_s == rec_m, f'{len(rec_s)} exchanges (250 wanted): {rec_s[-1:]} vs {rec_m[-1:]}'


def test_sent_force_balances_weight(settled):
    # Resting, the sent force balances the grains' weight; the contacts still ring slightly after each exchange,
    # so compare the mean over the last 50 exchanges.
    out_s = settled[4]
    mean = mean_fz(out_s)
    assert len(mean) == 1, 'mean force not printed:\n' + out_s[-500:]
    print(f'mean sent Fz (steps 2010-2500) {mean[0]:.6g} N, weight {WEIGHT:.6g} N')
    assert abs(mean[0] + WEIGHT) < 0.01 * WEIGHT, f'mean sent Fz {mean[0]} N vs {-WEIGHT} N (the weight, within 1 %)'


def test_one_and_two_dem_ranks_agree(settled, mock, work):
    # One DEM rank: the same physics (summation order differs, so not bit-identical): the mean force within 1 %.
    mean = mean_fz(settled[4])
    one = case_dir(work, 'one_rank')
    inp_1 = write_input(one, 'in.spawn', spawn_partner(mock, MOCK_ARGS))
    rc_1, out_1, t_1 = run(spawn_cmd(one, inp_1, np=1), one)
    assert rc_1 == 0, f'one DEM rank run failed (exit {rc_1}):\n' + out_1[-1500:]
    mean_1 = mean_fz(out_1)
    assert mean and mean_1, f'mean force not printed: {mean} (2 ranks), {mean_1} (1 rank)'
    print(f'mean sent Fz: 1 DEM rank {mean_1[0]:.6g} N, 2 DEM ranks {mean[0]:.6g} N')
    assert abs(mean_1[0] - mean[0]) < 0.01 * WEIGHT, f'1 and 2 DEM ranks: {mean_1[0]} vs {mean[0]} N (1 % of the weight)'


def test_reaction_reported_back(settled):
    # The reaction the structure reports is minus the force it received (mock equilibrium): column f_cpl[9] = -Fz.
    th_s = settled[0]
    fz = float(th_s[-1].split()[5])
    assert float(th_s[-1].split()[-2]) == -fz or abs(float(th_s[-1].split()[-2]) + fz) < 1e-12 * abs(fz), th_s[-1]


def test_spawn_fills_the_machine(mock, work):
    # `mpirun -np <cores> lmp` with a spawned partner and no oversubscription setting in the environment: the fix
    # asks Open MPI to place the spawned rank anyway (otherwise MPI_Comm_spawn waits forever for a free slot).
    c = case_dir(work, 'full')
    env = {k: v for k, v in os.environ.items() if 'oversubscribe' not in k.lower()}
    mpiexec = [a for a in MPIEXEC if a != '--oversubscribe']
    np = max(1, min(2, os.cpu_count() or 1))
    inp = write_input(c, 'in.spawn', spawn_partner(mock, f'--k 1e4 {PLATE}'), steps=200)
    rc, out, t = run(mpiexec + ['-np', str(np), LMP, '-in', inp], c, env=env)
    assert rc == 0, f'spawn with all {np} cores taken by lmp, no oversubscribe setting: exit {rc} after {t:.1f} s\n' + \
        out[-800:]


def expect_error(name, d, cmd, words, partner_words=()):
    """runs cmd and asserts that it stops with an ERROR line holding every word of `words` and, on any ERROR line,
    each of `partner_words`; returns (exit code, output, seconds)"""
    rc, out, t = run(cmd, d)
    errs = [l for l in out.splitlines() if 'ERROR' in l]
    ok = rc not in (0, None) and any(all(w in l for w in words) for l in errs)
    for w in partner_words:
        ok = ok and any(w in l for l in errs)
    assert ok, f'{name}: exit {rc} after {t:.1f} s; ERROR lines: {errs}\n' + out[-1200:]
    print(f'{name} ({t:.1f} s) ' + ' || '.join(e.strip() for e in errs[:2]))
    return rc, out, t


NO_SESSION = SMALL_INPUT_HEAD + """region box block 0 0.02 0 0.02 -0.005 0.02 units box
create_box 2 box
"""


@pytest.mark.parametrize('structure,ending', [('mock', 'end'), ('shellfe', 'end'), ('shellfe', 'error')])
def test_mpmd_partner_told_when_no_session(mock, work, structure, ending):
    # lmp's MPI_Finalize tells an MPMD partner that never got a session to stop (coupling/launch.h): Open MPI's
    # MPI_Finalize waits for every process of the launch, and the partner waits for Hello (the mock, an hour) or,
    # started without -in, for its input (shellfe, no time bound). The DEM input ends normally, or with an ERROR
    # of LIGGGHTS (error->all finalizes too).
    c = case_dir(work, f'no_session_{structure}_{ending}')
    inp = os.path.join(c, 'in.case')
    open(inp, 'w').write(NO_SESSION + ('fix bad all no/such/style\n' if ending == 'error' else ''))
    second = [mock] + shlex.split(MOCK_ARGS) if structure == 'mock' else [need(SHELLFE, 'DSPILE_SHELLFE'), '-partner']
    words = ['ended without shutting the coupling down', 'no fix shell/couple partner mpmd']
    _, out, _ = expect_error('no_session', c, MPIEXEC + ['-np', '1', LMP, '-in', inp, ':', '-np', '1'] + second, words)
    if ending == 'error':
        assert 'Invalid fix style' in out, 'the DEM side\'s own ERROR is not in the output:\n' + out[-1200:]


def test_mpmd_input_sent_to_a_structure_with_its_own(mock, work):
    # partner mpmd args "-in FILE" sends the structure its input; a structure started with its own refuses it at
    # the handshake, and both sides say so
    c = case_dir(work, 'input_twice')
    open(os.path.join(c, 'plates.in'), 'w').write('# sent, never read\n')
    inp = write_input(c, 'in.case', 'partner mpmd args "-in plates.in"', steps=0)
    expect_error('input_twice', c, MPIEXEC + ['-np', '1', LMP, '-in', inp, ':', '-np', '1', mock] +
                 shlex.split(MOCK_ARGS), ['handshake failed', "sent the structure's input", 'started with its own'])


def test_mesh_refused(mock, work):
    c = case_dir(work, 'refused')
    inp = write_input(c, 'in.case', spawn_partner(mock, PLATE), extra='expect_nodes 26')
    expect_error('mesh_refused', c, spawn_cmd(c, inp), ['handshake failed', 'expects 26 FE nodes, the structure has 25'],
                 partner_words=['DEM side refused the mesh'])


def test_stale_stl(mock, work):
    c = case_dir(work, 'stale')
    # A contact-face file written for another mesh (plate shifted by 1 mm in x) is read instead of the generated one.
    other = '--plate base 0.003 0.002 -0.0005 0.016 0 0 0 0.016 0 4 4 0.001 1'
    first = write_input(c, 'in.first', spawn_partner(mock, other), extra='stl_prefix old_', steps=0, stl='old_base.stl')
    rc, out, _ = run(spawn_cmd(c, first, 1), c)
    assert rc == 0 and os.path.exists(os.path.join(c, 'old_base.stl')), 'stale_stl preparation failed:\n' + out[-800:]
    inp = write_input(c, 'in.case', spawn_partner(mock, PLATE), stl='old_base.stl')
    expect_error('stale_stl', c, spawn_cmd(c, inp), ['not the one generated from this FE mesh'])


# The partner fails at step 20, after the outputs of steps 0 and 10 are written: it hangs (timeout 2 s), or it
# aborts the coupling with a reason. Both end the run through error->one and MPI_Abort, which does not flush stdio
# buffers; the fix flushes every stream first, so what was written before the failure is kept.
FAULTS = {'hangs': (' --hang-at-step 20', ['coupling timeout', 'at step 20', 'after 2 s',
                                            'node positions and velocities']),
          'aborts': (' --abort-at-step 20', ['aborted', 'at step 20', 'failure requested at step 20'])}


@pytest.fixture(scope='module')
def faults(mock, work):
    """faults(name): the run of FAULTS[name] (made once, on first use): folder, seconds"""
    done = {}

    def get(name):
        if name not in done:
            c = case_dir(work, name)
            inp = write_input(c, 'in.case', spawn_partner(mock, PLATE + FAULTS[name][0]), timeout=2)
            outputs = ('dump dmp all custom 10 particles.dump id x y z\n'
                       'variable st equal step\nfix prt all print 10 "STEP ${st}" file cpl.txt screen no\n')
            text = open(inp).read().replace('thermo 250\n', 'thermo 10\n' + outputs)
            open(inp, 'w').write(text)
            rc, out, t = expect_error('partner_' + name, c, spawn_cmd(c, inp), FAULTS[name][1])
            done[name] = c, t
        return done[name]
    return get


@pytest.fixture(params=list(FAULTS))
def fault(request, faults):
    """each partner failure in turn: name, folder"""
    return request.param, faults(request.param)[0]


def test_partner_hangs_waited_the_timeout(faults):
    t = faults('hangs')[1]
    assert t >= 2.0, f'partner_hangs ended after {t:.2f} s, before the 2 s timeout'


def test_partner_failure_log_kept(fault):
    name, c = fault
    logfile = os.path.join(c, 'log.liggghts')   # LIGGGHTS' default log name
    log = open(logfile, errors='replace').read() if os.path.exists(logfile) else ''
    rows = [l.split()[0] for l in thermo_lines(log)]
    assert rows[:2] == ['0', '10'] and FAULTS[name][1][0] in log, \
        f'partner_{name}: the log lost the thermo rows of steps 0 and 10 or the ERROR: ' \
        f'rows {rows}; files {sorted(os.listdir(c))}; log ends: {log[-600:]}'


def test_partner_failure_dump_kept(fault):
    name, c = fault
    dump = open(os.path.join(c, 'particles.dump')).read().splitlines()
    frames = [int(dump[i + 1]) for i, l in enumerate(dump) if l.startswith('ITEM: TIMESTEP')]
    assert frames == [0, 10], f'partner_{name}: dump frames {frames}, wanted [0, 10]'


def test_partner_failure_print_file_kept(fault):
    name, c = fault
    prt = open(os.path.join(c, 'cpl.txt')).read().splitlines()
    assert [l for l in prt if l.startswith('STEP')] == ['STEP 10'], f'partner_{name}: fix print file {prt}'


def test_partner_dies(mock, work):
    c = case_dir(work, 'dies')
    inp = write_input(c, 'in.case', spawn_partner(mock, PLATE + ' --die-at-step 20'), timeout=2)
    rc, out, t = run(spawn_cmd(c, inp), c)
    # Open MPI ends the whole job when a spawned process exits without MPI_Finalize; were it not to, the DEM side
    # would stop with its timeout error.
    assert rc not in (0, None) and ('exited with non-zero status' in out or 'coupling timeout' in out), \
        f'partner_dies: exit {rc} after {t:.1f} s\n' + out[-1200:]
    print(f'partner_dies ({t:.1f} s) exit status {rc}')


NAN_OUTPUTS = ('dump dmp all custom 10 particles.dump id x y z vx vy vz\n'
               'variable st equal step\nvariable fz equal f_cpl[3]\n'
               'fix prt all print 10 "STEP ${st} FZ ${fz}" file cpl.txt screen no\n'
               'restart 10 r.*.restart\n')


@pytest.fixture(scope='module')
def nan(mock, work):
    """the structure answers a NaN position at step 20: folder, input file"""
    c = case_dir(work, 'nan')
    inp = write_input(c, 'in.case', spawn_partner(mock, PLATE + ' --nan-at-step 20'), steps=100)
    text = open(inp).read().replace('{average}', '').replace('thermo 250\n', 'thermo 250\n' + NAN_OUTPUTS)
    open(inp, 'w').write(text)
    expect_error('partner_nan', c, spawn_cmd(c, inp),
                 ['answered non-finite numbers at step 20', 'position z of FE node 1007 is nan'],
                 partner_words=['DEM side aborted the coupling'])
    return c, inp


# What the run wrote before the failure is complete: dump frames of steps 0 and 10 (49 atoms each), the print
# line of step 10, the restart file of step 10 (and none of step 20: the run stopped in that step).
def test_partner_nan_dump_intact(nan):
    dump = open(os.path.join(nan[0], 'particles.dump')).read().splitlines()
    frames = [int(dump[i + 1]) for i, l in enumerate(dump) if l.startswith('ITEM: TIMESTEP')]
    assert frames == [0, 10] and len(dump) == 2 * (9 + 49), \
        f'partner_nan: dump not intact: frames {frames}, {len(dump)} lines (frames 0 and 10, complete, wanted)'


def test_partner_nan_print_file_intact(nan):
    prt = open(os.path.join(nan[0], 'cpl.txt')).read().splitlines()
    assert [l.split()[:2] for l in prt if l.startswith('STEP')] == [['STEP', '10']], f'partner_nan: fix print file {prt}'


def test_partner_nan_last_restart_file_kept(nan):
    c = nan[0]
    assert os.path.exists(os.path.join(c, 'r.10.restart')) and not os.path.exists(os.path.join(c, 'r.20.restart')), \
        f'partner_nan: restart files {sorted(os.listdir(c))} (r.10.restart and no r.20.restart wanted)'


def test_partner_nan_restart_file_continues(nan):
    # The kept restart file continues a coupled run (fresh process, the same fixes, a partner without the fault).
    c, inp = nan
    body = open(inp).read()
    head, tail = body.split('lattice sc')[0], body[body.index('neighbor '):]
    head = head[:head.index('region box')] + 'read_restart r.10.restart\n'
    tail = tail.replace(' --nan-at-step 20', '').replace(NAN_OUTPUTS, '').replace('create_atoms 1 region grains\n', '')
    tail = '\n'.join(l for l in tail.splitlines() if not l.startswith(('lattice', 'region grains', 'set atom'))) + '\n'
    tail = tail.replace('run 100', 'run 20')
    open(os.path.join(c, 'in.continue'), 'w').write(head + tail)
    rc, out, t = run(spawn_cmd(c, 'in.continue'), c)
    assert rc == 0 and 'restored the fix and the structure partner (mock 1) at step 10' in out, \
        'partner_nan: the kept restart file does not continue the coupled run:\n' + out[-1500:]
