"""Checkpoints of the main job's preparation (doc/checkpoints.md): a coupled in.hload run stopped during its
preparation, by SIGKILL in the radius growth or by SIGTERM in the confinement, resumed from its newest checkpoint
(scripts/resume_point.py --lmp-vars, in.hload -var resume_prep S) against the same run uninterrupted.

Runs (1 DEM rank unless said, N particles Toyoura x36, head travel D_END, plates shell with the tests' coarser mesh,
a checkpoint every CKPT steps). The preparation (--prep-method) is the main job's (expand: radius expansion, gravity:
HLOAD_PREP_SETUP) or the wall compression without gravity of the other coupled tests (walls: HLOAD_TEST_SETUP,
checkpointed from the insertion, all in the confinement stage):
  whole    uninterrupted;
  single   uninterrupted, ckpt_every 0: no checkpoint;
  killed   SIGKILL to every process of the run (mpirun, lmp) a random moment into a randomly chosen run of the
           preparation (expand: of the growth; walls: one of the confinement's 10000-step runs after its first),
           then resumed in its folder from its newest checkpoint, step S;
  term     SIGTERM to mpirun alone (a batch system's time limit, `kill`) a random moment into the confinement
           (expand: its first run; walls: a random one of its runs 3 to 5): the run writes the checkpoint of the
           step it stops at and ends; then resumed from it;
  killed_at_boundary  (walls) as killed with a checkpoint every 10000 steps, the confinement's run length: the
           newest checkpoint lies at the end of a run;
  split    for each of the two, as `single` with the preparation's run under way at S split there (prep_split):
           a run boundary at S in one process, the scale of what a restart may do (run_hload_resume.py);
  ranks2   as `whole` on 2 DEM ranks: the scale of DEM's scatter (another summation order from the start);
  term_on2ranks  a copy of term's folder, made before its resume, resumed on 2 DEM ranks: a restart 1 -> 2 ranks
           (LIGGGHTS redistributes the particles).
Checks:
  * the preparation's checkpoints do not change the run: `whole` = `single` to all digits, every CSV;
  * `whole` kept the two newest preparation checkpoints and logged its preparation's runs; `single` wrote none;
  * resume_point.py finds the preparation's checkpoint of the stage stopped in (growth, confinement) and says
    `-var resume_prep S`; a resume with another setting is refused, naming the variable;
  * killed_at_boundary resumed is the uninterrupted run, every CSV to all digits (the servo walls' velocities
    through fix mesh/servo/state, the contact histories as the step left them: doc/fix_checkpoint.md);
  * term: the run stops by itself at a step S with fix checkpoint's line, and its checkpoint is complete;
  * each resumed run (killed, term, term_on2ranks) ends cleanly, and its load_displacement.csv has the uninterrupted run's rows: as many, none
    lost or repeated, at the same head displacements;
  * killed and term resumed are the run split at their step S (`split`), every CSV to all digits: both have the
    state of step S (the restart file holds it exactly, with the contact histories of that step and the servo
    walls' velocities) and one run set-up there. Until 2026-12-22 each run set-up of in.hload also lost the pair
    contact histories (a LIGGGHTS 3.8 defect, liggghts_src/models/neighbor_lists_kept.h) except the first
    after a read_restart, so a resumed run could only be held to a statistical bound, and failed it once in CI (SIGTERM
    at step 49100: 5.87 N against 1.15 N for the split run plus 1.87 N for 2 ranks);
  * term_on2ranks (another rank count from S on, so no run to match to all digits): its loads differ from
    `whole`'s by no more than a run boundary at S and the rank count together move them (the sum of the two
    largest differences, as run_hload_resume.py's restarts across rank counts).
usage: python3 -m pytest run_hload_resume_prep.py --particles N --d-end D_END --ckpt-every CKPT
       [--prep-method expand|walls]   (lmp, shellfe, mpiexec from DSPILE_LMP / DSPILE_SHELLFE / DSPILE_MPIEXEC).
       The runs are module fixtures.
"""
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time

import pytest

from dspile_checks import (HLOAD_PREP_SETUP, HLOAD_TEST_SETUP, SRC, hload_checkpoint_size, hload_cmd, kill_session,
                           hload_load_rows, option, run, run_hload)

GUARD = 600.0
RESUME_POINT = os.path.join(SRC, 'scripts', 'resume_point.py')
STOP_LINE = re.compile(r'fix checkpoint: run stopped by (SIG\w+) at step (\d+), after its checkpoint (\S+);')
CSV_FILES = ('load_displacement.csv', 'centre_stress.csv', 'specimen_stress.csv')


@pytest.fixture(scope='module')
def size(request):
    """N, d_end [m] and the checkpoint options of every run"""
    return hload_checkpoint_size(request.config)


@pytest.fixture(scope='module')
def method(request):
    """the preparation method (--prep-method), its set-up of the runs and the stages its checkpoints cover"""
    name = option(request.config, 'prep_method')
    if name == 'walls':
        return dict(name=name, setup=HLOAD_TEST_SETUP, stages={'confinement'})
    return dict(name=name, setup=HLOAD_PREP_SETUP, stages={'growth', 'confinement'})


@pytest.fixture(scope='module')
def top(tmp_path_factory):
    return str(tmp_path_factory.mktemp('hload_resume_prep'))


def prep_run(tag, top, size, method, *extra, np=1):
    n, d_end, _ = size
    out, rc, text = run_hload(tag, top, n, d_end, *extra, guard=GUARD, np=np, setup=method['setup'])
    assert rc == 0, f'run {tag} did not end cleanly (exit {rc}):\n' + text[-2000:]
    return out


def largest_difference(rows, reference):
    """max |load - reference load| over the rows, matched by their place (the same head displacement)"""
    return max(abs(a[1] - b[1]) for a, b in zip(rows, reference))


@pytest.fixture(scope='module')
def whole(size, top, method):
    return prep_run('whole', top, size, method, *size[2])


@pytest.fixture(scope='module')
def single(size, top, method):
    return prep_run('single', top, size, method, '-var', 'ckpt_every', '0')


@pytest.fixture(scope='module')
def ranks2(size, top, method, whole):
    out = prep_run('ranks2', top, size, method, *size[2], np=2)
    return largest_difference(hload_load_rows(out), hload_load_rows(whole))


def test_checkpoints_do_not_change_the_run(whole, single):
    for name in CSV_FILES:
        a, b = (open(os.path.join(o, name)).read() for o in (whole, single))
        assert a == b, f'{name} differs with and without the preparation\'s checkpoints'


def test_checkpoint_files(whole, single, method):
    ck = os.listdir(os.path.join(whole, 'checkpoint'))
    prep = [f for f in ck if re.fullmatch(r'prep_\d+\.restart', f)]
    assert len(prep) == 2, f'{len(prep)} preparation checkpoints kept, wanted the two newest: {ck}'
    assert 'preparation.settings' in ck and 'prep_runs.txt' in ck, f'the preparation\'s settings or runs\' log missing: {ck}'
    runs = [l.split() for l in open(os.path.join(whole, 'checkpoint', 'prep_runs.txt')) if not l.startswith('#')]
    stages = {r[2] for r in runs}
    assert stages == method['stages'], f'the runs\' log has the stages {stages}, wanted {method["stages"]}'
    assert all(int(a[1]) == int(b[0]) for a, b in zip(runs, runs[1:])), 'the logged runs do not follow each other'
    ck0 = os.listdir(os.path.join(single, 'checkpoint')) if os.path.isdir(os.path.join(single, 'checkpoint')) else []
    assert not [f for f in ck0 if f.startswith('prep')], f'ckpt_every 0 wrote preparation checkpoints: {ck0}'


def log_lines(out):
    path = os.path.join(out, 'log.lammps')
    return open(path, errors='replace').read().splitlines() if os.path.exists(path) else []


def logged_runs(out, stage):
    """the preparation's runs of that stage logged so far (prep_runs.txt is opened, written and closed per line)"""
    path = os.path.join(out, 'checkpoint', 'prep_runs.txt')
    lines = open(path, errors='replace').read().splitlines() if os.path.exists(path) else []
    return len([l for l in lines if l.split()[2:3] == [stage]])


def stop_during_preparation(tag, top, size, method, sig, ready):
    """starts the run in top/tag and sends sig once ready(folder) is true and a random delay of up to 0.3 s more
    has passed: SIGKILL to every process of the run, anything else to mpirun alone; returns (folder, exit
    status)"""
    n, d_end, ck = size
    out = os.path.join(top, tag)
    os.makedirs(out)
    p = subprocess.Popen(hload_cmd(out, n, d_end, *ck, setup=method['setup']), cwd=out, stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL, start_new_session=True)
    delay = random.Random().uniform(0.0, 0.3)
    t0, when = time.time(), None
    while p.poll() is None and time.time() - t0 < GUARD:
        if when is None and ready(out):
            when = time.time() + delay
        if when is not None and time.time() >= when:
            if sig == signal.SIGKILL:
                kill_session(p.pid)
            else:
                p.send_signal(sig)
            break
        time.sleep(0.02)
    try:
        p.wait(timeout=60)
    except subprocess.TimeoutExpired:
        pass
    kill_session(p.pid)   # (after a stop signal: anything left, so that nothing writes into the folder any more)
    p.wait()
    text = '\n'.join(log_lines(out))
    print(f'{tag}: {signal.Signals(sig).name} {delay:.2f} s after the chosen moment (exit {p.returncode})')
    assert 'preparation: specimen' not in text and 'specimen before loading' not in text, \
        f'{tag}: the run was not stopped during its preparation'
    return out, p.returncode


def resume_args(out):
    r = subprocess.run([sys.executable, RESUME_POINT, '--lmp-vars', out], capture_output=True, text=True)
    assert r.returncode == 0, 'resume_point.py found no complete checkpoint: ' + r.stderr
    return r.stdout.split(), r.stderr


@pytest.fixture(scope='module')
def killed(size, top, method):
    """SIGKILL during the m-th run of the growth (expand: m random in 10..80 of its 91 runs of 500 steps; the first
    checkpoint, at step 8000, is written in the 8th) or of the confinement (walls: m random in 2..5 of its 6 to 8
    runs of 10000 steps, each with two checkpoints)"""
    stage, first, last = ('confinement', 2, 5) if method['name'] == 'walls' else ('growth', 10, 80)
    m = random.Random().randint(first, last)

    def ready(out):
        return logged_runs(out, stage) >= m
    out, rc = stop_during_preparation('killed', top, size, method, signal.SIGKILL, ready)
    assert rc != 0, 'the killed run ended cleanly'
    args, said = resume_args(out)
    assert args[:2] == ['-var', 'resume_prep'] and f'its {stage} run' in said, \
        f'resume_point.py did not find a checkpoint of the {stage}: {args} {said}'
    return out, int(args[2])


@pytest.fixture(scope='module')
def term(size, top, method):
    """SIGTERM to mpirun a random moment into the confinement's first run (expand) or a random one of its runs 3 to
    5 (walls; the first is the insertion's)"""
    m = random.Random().randint(3, 5) if method['name'] == 'walls' else 1
    out, rc = stop_during_preparation('term', top, size, method, signal.SIGTERM,
                                      lambda o: logged_runs(o, 'confinement') >= m)
    text = '\n'.join(log_lines(out))
    m = STOP_LINE.search(text)
    assert rc != 0 and m, f'the run did not stop by itself after a checkpoint (exit {rc}):\n' + text[-1500:]
    assert m.group(1) == 'SIGTERM' and os.path.exists(m.group(3)), f'stop line: {m.group(0)}'
    assert not [f for f in os.listdir(os.path.join(out, 'checkpoint')) if f.endswith('.tmp')], 'a .tmp file is left'
    args, said = resume_args(out)
    assert args == ['-var', 'resume_prep', m.group(2)] and 'its confinement run' in said, \
        f'resume_point.py did not find the stop step\'s checkpoint of the confinement: {args} {said}'
    on2 = os.path.join(top, 'term_on2ranks')
    shutil.copytree(out, on2)
    return out, int(m.group(2))


@pytest.fixture(scope='module')
def killed_at_boundary(size, top, method):
    """walls: as killed, with a checkpoint every 10000 steps, the confinement's run length (its runs start at step
    0), so that the newest checkpoint lies at the end of a run: SIGKILL during run m (random in 3..5), resumed from
    step 10000 (m - 1)"""
    if method['name'] != 'walls':
        pytest.skip('expand: the growth runs of 500 steps start at step 4002, so no checkpoint lies at a run\'s end')
    m = random.Random().randint(3, 5)
    n, d_end, _ = size
    at = (n, d_end, ['-var', 'ckpt_every', '10000'])
    out, rc = stop_during_preparation('killed_at_boundary', top, at, method, signal.SIGKILL,
                                      lambda o: logged_runs(o, 'confinement') >= m)
    assert rc != 0, 'the killed run ended cleanly'
    args, said = resume_args(out)
    assert args[:2] == ['-var', 'resume_prep'] and int(args[2]) % 10000 == 0, \
        f'resume_point.py did not find a checkpoint at the end of a confinement run: {args} {said}'
    return out, int(args[2]), at


def test_resumed_at_a_run_boundary_is_the_uninterrupted_run(size, method, whole, killed_at_boundary):
    """A checkpoint at the end of a run, resumed: every step as the uninterrupted run's (a run boundary is there
    in both), so the CSVs must be the same to all digits. The servo walls' velocities come back through fix
    mesh/servo/state; without it the walls stood still for the resumed run's first step, and the loads ended
    1.1 N of 24.4 N apart (measured on 800 particles resumed at step 40000)."""
    out, s, at = killed_at_boundary
    n, d_end, ck = at
    rc, text, secs = run(hload_cmd(out, n, d_end, *ck, '-var', 'resume_prep', str(s), setup=method['setup']), out,
                         GUARD)
    print(f'resumed at the run boundary {s}: {secs:.1f} s')
    assert rc == 0, f'the run resumed from step {s} did not end cleanly (exit {rc}):\n' + text[-2500:]
    for name in CSV_FILES:
        a, b = (open(os.path.join(o, name)).read() for o in (whole, out))
        assert a == b, f'{name}: the run resumed at the run boundary {s} is not the uninterrupted run'


@pytest.fixture(scope='module')
def term_on2ranks(term, top):
    """a copy of the term run's folder, made before its resume: the checkpoint of 1 rank resumed on 2"""
    return os.path.join(top, 'term_on2ranks'), term[1], 2


def test_resume_with_other_settings_refused(size, method, killed):
    out, s = killed
    n, d_end, ck = size
    rc, text, _ = run(hload_cmd(out, n, d_end, *ck, '-var', 'resume_prep', str(s), '-var', 'fric', '0.5',
                                setup=method['setup']), out, GUARD)
    assert rc != 0 and 'variable fric = 0.5; allowed: 0.65' in text, \
        f'a resume with fric 0.5 was not refused naming it (exit {rc}):\n' + text[-1500:]


def resumed(size, method, stopped):
    out, s, np = (stopped + (1,))[:3]
    n, d_end, ck = size
    rc, text, secs = run(hload_cmd(out, n, d_end, *ck, '-var', 'resume_prep', str(s), setup=method['setup'],
                                   np=np), out, GUARD)
    print(f'resumed from step {s} on {np} DEM rank(s): {secs:.1f} s')
    assert rc == 0, f'the run resumed from step {s} did not end cleanly (exit {rc}):\n' + text[-2500:]
    assert f'resume: the preparation from step {s}' in text
    return hload_load_rows(out)


@pytest.fixture(scope='module')
def splits(size, top, method):
    """step S -> (folder, load rows) of the run split at S (made once per step: term and term_on2ranks share one)"""
    made = {}

    def split_at(s):
        if s not in made:
            out = prep_run(f'split_{s}', top, size, method, '-var', 'ckpt_every', '0', '-var', 'prep_split', str(s))
            made[s] = out, hload_load_rows(out)
        return made[s]
    return split_at


@pytest.mark.parametrize('case', ['killed', 'term', 'term_on2ranks'])
def test_resumed_preparation(request, size, method, whole, ranks2, splits, case):
    stopped = request.getfixturevalue(case)
    rows, ref = resumed(size, method, stopped), hload_load_rows(whole)
    steps = [int(l.split(',')[0]) for l in open(os.path.join(stopped[0], 'load_displacement.csv')) if l[:1].isdigit()]
    assert len(steps) == len(set(steps)) == len(ref) and steps == sorted(steps), \
        f'{case}: rows lost or repeated: steps {steps}, {len(ref)} rows uninterrupted'
    assert [r[0] for r in rows] == [r[0] for r in ref], f'{case}: not the uninterrupted run\'s head displacements'
    d_resume = largest_difference(rows, ref)
    split_out, split_rows = splits(stopped[1])
    d_split = largest_difference(split_rows, ref)
    print(f'{case}, resumed from step {stopped[1]}: largest load difference from the uninterrupted run '
          f'{d_resume:.4g} N; the run split there {d_split:.4g} N, 2 ranks {ranks2:.4g} N (load at the end '
          f'{ref[-1][1]:.4g} N)')
    if case == 'term_on2ranks':
        # another rank count: another summation order from step S on, so no run to match to all digits
        assert d_resume <= d_split + ranks2, \
            f'{case}: the resumed loads are farther from the uninterrupted ones than a run boundary and the rank ' \
            f'count together move them: {d_resume} > {d_split} + {ranks2}'
        return
    # On the same rank count a run resumed from step S has exactly what the run split at S has: the state of step S
    # (the restart file, the contact histories copied, the servo walls' velocities) and one run set-up there.
    for name in CSV_FILES:
        a, b = (open(os.path.join(o, name)).read() for o in (split_out, stopped[0]))
        assert a == b, f'{case}: {name} of the run resumed from step {stopped[1]} is not the run split there'
