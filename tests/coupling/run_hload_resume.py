"""Checkpoints of the main job (doc/checkpoints.md): a coupled in.hload run killed with SIGKILL during the loading
and resumed from its newest checkpoint (scripts/resume_point.py, in.hload -var resume S) against the same run
uninterrupted.

Runs (1 DEM rank, N particles Toyoura x36, head travel D_END, plates shell, head guided):
  whole     uninterrupted, a checkpoint every CKPT steps (fix checkpoint, during the run);
  single    uninterrupted, ckpt_every 0: no checkpoint;
  killed    as `whole`, killed with SIGKILL (the whole process group: lmp and the spawned shellfe) at a random
            moment after its first checkpoint inside the loading (the one at the loading's first step is not
            counted), then resumed in the same folder from its newest checkpoint, step S;
  split     as `single`, with the loading as two runs split at S (load_split): what LIGGGHTS itself does at a run
            boundary, which a resumed run cannot avoid (read_restart, then a new run: neighbour lists, contacts
            and the fixes are set up again; doc/fix_shell_couple.md, Restart). It is the reference scale;
  ranks2    as `whole` on 2 DEM ranks: the scale of the rank count (another summation order, DEM's chaos);
  on2ranks  the killed run's folder (copied before its resume) resumed on 2 DEM ranks: a restart 1 -> 2 ranks;
  on1rank   a copy of ranks2's folder, its newest checkpoint removed, resumed on 1 rank from the one before: a
            restart 2 -> 1 ranks;
  mpmd      the killed run's folder (copied before its resume) resumed with shellfe as the second application of
            one mpirun (partner mpmd): a restart spawned -> MPMD.
Checks:
  * checkpoints do not change the run: `whole` = `single` to all digits (load_displacement.csv);
  * resume_point.py finds a complete checkpoint and cuts the CSVs there; the resumed run ends cleanly;
  * load_displacement.csv of the resumed run has exactly the steps of `whole` (no row lost or repeated) and its
    rows up to the checkpoint are `whole`'s, to all digits;
  * after S the resumed loads lie no farther from the run split at S (`split`) than the rank count moves the run
    (`ranks2`): both runs have the state of S and one run set-up there (test_resumed_is_the_run_split_there says
    what the criterion was before 2026-12-22, and why);
  * resumed on 2 ranks: ends cleanly with the same rows, and after S its load is no farther from `whole` than the
    run boundary and the rank count together move it (the sum of the two largest differences); resumed on 1 rank
    from the 2-rank run's checkpoint: the same, against `ranks2`;
  * resumed under MPMD: the same steps, rows up to S identical, after S as the spawned resume against `split`; its
    particle snapshots (text dumps there) become .vtp files with the dumps' positions and radii;
  * a new run under MPMD (shellfe -partner receives plates.in from fix shell/couple after the preparation) has every
    row of the uninterrupted spawned run, to all digits;
  * the restored partner writes its own plate series (plates_from_S.pvd) and the first series stays;
  * bad input: a resume with another setting (fric) is refused naming the variable, its value and the
    checkpoint's; resume_point.py on a folder without checkpoints stops with a message; a resume with plates
    rigid is refused (the checkpoint is of plates shell; a run with plates rigid or head particles writes none).
usage: python3 -m pytest run_hload_resume.py --particles N --d-end D_END --ckpt-every CKPT   (lmp, shellfe, mpiexec
       from DSPILE_LMP / DSPILE_SHELLFE / DSPILE_MPIEXEC). The runs are module fixtures, made in the order of the
       checks that need them.
"""
import os
import random
import shutil
import subprocess
import sys
import time

import pytest

from dspile_checks import (SHELLFE, SRC, hload_checkpoint_size, hload_cmd, hload_loads, hload_steps, kill_session,
                          largest_load_difference, largest_row_difference, run, run_hload, run_log)

GUARD = 600.0
RESUME_POINT = os.path.join(SRC, 'scripts', 'resume_point.py')
DUMP_TO_VTP = os.path.join(SRC, 'scripts', 'dump_to_vtp.py')


@pytest.fixture(scope='module')
def size(request):
    """N, d_end [m] and the checkpoint options of every run"""
    return hload_checkpoint_size(request.config)


@pytest.fixture(scope='module')
def top(tmp_path_factory):
    return str(tmp_path_factory.mktemp('hload_resume'))


@pytest.fixture(scope='module')
def whole(size, top):
    n, d_end, ck = size
    out, rc, text = run_hload('whole', top, n, d_end, *ck, guard=GUARD)
    assert rc == 0, f'uninterrupted run with checkpoints did not end cleanly (exit {rc}):\n' + text[-2000:]
    return out, hload_loads(out)


@pytest.fixture(scope='module')
def single(size, top):
    n, d_end, _ = size
    out, rc, text = run_hload('single', top, n, d_end, '-var', 'ckpt_every', '0', guard=GUARD)
    assert rc == 0, f'uninterrupted run without checkpoints did not end cleanly (exit {rc}):\n' + text[-2000:]
    return out, hload_loads(out)


def test_checkpoints_do_not_change_the_run(whole, single):
    lw, ls_ = whole[1], single[1]
    assert lw == ls_, f'with and without checkpoints the loads differ ({len(lw)} vs {len(ls_)} rows)'


def test_uninterrupted_run_keeps_two_newest_checkpoints(whole):
    names = os.listdir(os.path.join(whole[0], 'checkpoint'))
    n_ck = len([f for f in names if f.startswith('hload_') and f.endswith('.restart')])   # (the loading's)
    assert n_ck == 2, f'{n_ck} checkpoints kept, wanted the two newest: {names}'


@pytest.fixture(scope='module')
def killed(size, top, whole):
    """the killed run: SIGKILL to the process group at a random moment after the first checkpoint inside the
    loading is complete; its folder, and a copy of it (on2ranks) made before any resume"""
    n, d_end, ck = size
    killed = os.path.join(top, 'killed')
    os.makedirs(killed)
    rnd = random.Random()
    delay = rnd.uniform(0.0, 1.0)
    p = subprocess.Popen(hload_cmd(killed, n, d_end, *ck), cwd=killed, stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL, start_new_session=True)
    t0, first = time.time(), None
    while p.poll() is None and time.time() - t0 < GUARD:
        cks = [f for f in os.listdir(os.path.join(killed, 'checkpoint'))] if os.path.isdir(
            os.path.join(killed, 'checkpoint')) else []
        # (the first checkpoint is the loading's first step: wait for the next one, so that S is inside the loading)
        if first is None and len([f for f in cks if f.startswith('hload_') and f.endswith('.restart')]) >= 2:
            first = time.time()
        if first is not None and time.time() - first >= delay:
            kill_session(p.pid)   # (every process: mpirun's ranks and the partner are in process groups of their own)
            break
        time.sleep(0.05)
    p.wait()
    done = 'horizontal loading done' in open(os.path.join(killed, 'log.lammps'), errors='replace').read()
    print(f'killed {delay:.2f} s after the first checkpoint inside the loading (rc {p.returncode})')
    assert p.returncode != 0 and not done, f'the run was not killed during the loading (rc {p.returncode})'
    on2 = os.path.join(top, 'on2ranks')
    shutil.copytree(killed, on2)
    mpmd = os.path.join(top, 'mpmd')
    shutil.copytree(killed, mpmd)
    return killed, on2, mpmd


@pytest.fixture(scope='module')
def step(killed):
    """the step S of the killed run's newest complete checkpoint (resume_point.py)"""
    r = subprocess.run([sys.executable, RESUME_POINT, killed[0]], capture_output=True, text=True)
    assert r.returncode == 0, 'resume_point.py found no complete checkpoint: ' + r.stderr
    s = int(r.stdout.split()[-1])
    print(f'resuming from step {s}')
    return s


@pytest.fixture(scope='module')
def resumed(size, killed, step):
    """the killed run resumed from step S in its folder: its loads"""
    n, d_end, ck = size
    rc, text, secs = run(hload_cmd(killed[0], n, d_end, *ck, '-var', 'resume', str(step)), killed[0], GUARD)
    print(f'resumed run: {secs:.1f} s')
    assert rc == 0, f'the resumed run did not end cleanly (exit {rc}):\n' + text[-2500:]
    return hload_loads(killed[0])


def test_no_row_lost_or_repeated(whole, killed, resumed):
    assert hload_steps(killed[0]) == hload_steps(whole[0]), \
        f"the resumed file's steps are not the uninterrupted run's: {hload_steps(killed[0])} vs {hload_steps(whole[0])}"


def test_rows_up_to_checkpoint_identical(whole, resumed, step):
    lw = whole[1]
    before = [s for s in lw if s <= step]
    differ = [s for s in before if resumed.get(s) != lw[s]]
    assert not differ, f"rows up to the checkpoint differ from the uninterrupted run's at steps {differ}"


@pytest.fixture(scope='module')
def after(whole, step):
    """the output steps of `whole` after S"""
    return [s for s in whole[1] if s > step]


@pytest.fixture(scope='module')
def split_run(size, top, killed, step):
    """the run split at S (load_split, no checkpoints): its folder"""
    n, d_end, _ = size
    ls0 = int(float(next(l.split()[3] for l in open(os.path.join(killed[0], 'checkpoint', 'loading.vars'))
                         if l.startswith('variable ls0 '))))
    split, rc, text = run_hload('split', top, n, d_end, '-var', 'ckpt_every', '0', '-var', 'load_split',
                                str(step - ls0), guard=GUARD)
    assert rc == 0, f'the run split at the checkpoint step did not end cleanly (exit {rc}):\n' + text[-2000:]
    return split


@pytest.fixture(scope='module')
def d_boundary(whole, after, split_run):
    """the largest load difference after S of the run split at S (a run boundary) from `whole`"""
    return largest_load_difference(hload_loads(split_run), whole[1], after)


def test_resumed_is_the_run_split_there(whole, resumed, step, after, d_boundary, split_run, ranks2):
    """Resumed from S the run has what the run split at S has: the state of step S (the restart file, the contact
    histories of that step, the servo walls' velocities, fix shell/couple's and the partner's state) and one run
    set-up there. What is left between the two starts at round-off (measured: 4e-9 N 500 steps after S, 0.005 N at
    the end, where the split run is 1.96 N from the uninterrupted one), so after S the resumed loads must lie no
    farther from the split run's than the rank count moves the run (`ranks2`, another summation order from the
    start). Until 2026-12-22 each run set-up of in.hload lost the pair contact histories except the first after
    read_restart (liggghts_src/models/neighbor_lists_kept.h) and a plate made again from a checkpoint had other
    contact edges (include/hload_plate_walls.in): the split and the resumed runs were then different runs, and the
    resumed one was only required to be no farther from the uninterrupted run than the split one."""
    lw, d_ranks = whole[1], ranks2[2]
    d_resume = largest_load_difference(resumed, lw, after)
    d_to_split = largest_load_difference(resumed, hload_loads(split_run), after)
    print(f'largest load difference after step {step}: resumed - split there {d_to_split:.4g} N; resumed - '
          f'uninterrupted {d_resume:.4g} N; split - uninterrupted {d_boundary:.4g} N; 2 ranks - 1 rank '
          f'{d_ranks:.4g} N (load at the end {lw[max(lw)]:.4g} N)')
    assert d_to_split <= d_ranks, \
        f'after the checkpoint the resumed loads are farther from the run split at S than the rank count moves ' \
        f'the run: {d_to_split} > {d_ranks}'


@pytest.fixture(scope='module')
def ranks2(size, top, whole, after):
    """`whole` on 2 DEM ranks: folder, loads, largest load difference after S from `whole`"""
    n, d_end, ck = size
    out, rc, text = run_hload('ranks2', top, n, d_end, *ck, guard=GUARD, np=2)
    assert rc == 0, f'the uninterrupted run on 2 ranks did not end cleanly (exit {rc}):\n' + text[-2000:]
    return out, hload_loads(out), largest_row_difference(out, whole[0], len(after))


@pytest.fixture(scope='module')
def on2(size, killed, step, ranks2):
    """a restart on another rank count: the same checkpoint resumed on 2 DEM ranks; its loads"""
    n, d_end, ck = size
    subprocess.run([sys.executable, RESUME_POINT, killed[1]], capture_output=True, text=True)
    rc, text, secs = run(hload_cmd(killed[1], n, d_end, *ck, '-var', 'resume', str(step), np=2), killed[1], GUARD)
    print(f'resumed on 2 ranks: {secs:.1f} s')
    assert rc == 0, f'the checkpoint of a 1-rank run does not resume on 2 ranks (exit {rc}):\n' + text[-2500:]
    return hload_loads(killed[1])


def test_resumed_on_2_ranks_same_steps(whole, killed, on2):
    assert hload_steps(killed[1]) == hload_steps(whole[0]), \
        f"resumed on 2 ranks: not the uninterrupted run's steps: {hload_steps(killed[1])}"


def test_resumed_on_2_ranks_within_boundary_and_rank_count(whole, step, after, d_boundary, ranks2, on2):
    lw, d_ranks = whole[1], ranks2[2]
    d_on2 = largest_load_difference(on2, lw, after)
    print(f'after step {step}: resumed on 2 ranks - uninterrupted {d_on2:.4g} N; 2 ranks - 1 rank, '
          f'uninterrupted: {d_ranks:.4g} N; run boundary {d_boundary:.4g} N')
    assert d_on2 <= d_boundary + d_ranks, \
        f'resumed on 2 ranks: farther from the uninterrupted run than a run boundary and the rank count: ' \
        f'{d_on2} > {d_boundary} + {d_ranks}'


def test_resumed_on_1_rank_from_a_2_rank_checkpoint(size, top, ranks2, d_boundary):
    # a restart 2 -> 1 ranks: ranks2's checkpoint before its last one, resumed on 1 rank
    n, d_end, ck = size
    out2, lr2, d_ranks = ranks2
    on1 = os.path.join(top, 'on1rank')
    shutil.copytree(out2, on1)
    cks = sorted(int(f[6:-8]) for f in os.listdir(os.path.join(on1, 'checkpoint'))
                 if f.startswith('hload_') and f.endswith('.restart'))
    os.remove(os.path.join(on1, 'checkpoint', f'hload_{cks[-1]}.restart'))
    r = subprocess.run([sys.executable, RESUME_POINT, on1], capture_output=True, text=True)
    s1 = int(r.stdout.split()[-1]) if r.returncode == 0 else None
    rc, text, secs = run(hload_cmd(on1, n, d_end, *ck, '-var', 'resume', str(s1)), on1, GUARD)
    print(f'the 2-rank run resumed on 1 rank from step {s1}: {secs:.1f} s')
    assert rc == 0 and s1 is not None, \
        f'the checkpoint of a 2-rank run does not resume on 1 rank (exit {rc}, step {s1}):\n' + text[-2500:]
    l1 = hload_loads(on1)
    after1 = [s for s in lr2 if s > s1]
    d_on1 = largest_load_difference(l1, lr2, after1)
    print(f'after step {s1}: resumed on 1 rank - 2-rank uninterrupted {d_on1:.4g} N')
    assert hload_steps(on1) == hload_steps(out2) and d_on1 <= d_boundary + d_ranks, \
        "resumed on 1 rank: not the 2-rank run's steps, or farther from it than a run boundary and the rank count: " \
        f'{d_on1} > {d_boundary} + {d_ranks}'


@pytest.fixture(scope='module')
def on_mpmd(size, killed, step):
    """spawned -> MPMD: the same checkpoint resumed with shellfe as the second application of the mpirun (in.hload
    -var partner mpmd), started as `shellfe -partner`: fix shell/couple sends it the checkpointed run's plates.in
    and its options (the checkpoint's shellfe_opts, the restored partner's output prefix); its loads"""
    n, d_end, ck = size
    out = killed[2]
    subprocess.run([sys.executable, RESUME_POINT, out], capture_output=True, text=True)
    cmd = hload_cmd(out, n, d_end, *ck, '-var', 'resume', str(step), '-var', 'partner', 'mpmd') + \
        [':', '-np', '1', SHELLFE, '-partner']
    rc, text, secs = run(cmd, out, GUARD)
    print(f'resumed under MPMD: {secs:.1f} s')
    assert rc == 0, f'the checkpoint of a spawned run does not resume under MPMD (exit {rc}):\n' + text[-2500:]
    r = subprocess.run([sys.executable, DUMP_TO_VTP, out], capture_output=True, text=True)
    assert r.returncode == 0, 'scripts/dump_to_vtp.py failed: ' + r.stderr
    return hload_loads(out)


def test_resumed_under_mpmd(whole, killed, step, after, resumed, on_mpmd, split_run, ranks2):
    # the same steps, the rows up to S the uninterrupted run's, and after S no farther from the run split at S than
    # the rank count moves the run (the same bound as the spawned resume; the launch changes no computation)
    lw, d_ranks = whole[1], ranks2[2]
    d_mpmd = largest_load_difference(on_mpmd, hload_loads(split_run), after)
    same_as_spawned = all(on_mpmd.get(s) == resumed.get(s) for s in lw)
    print(f'after step {step}: resumed under MPMD - split there {d_mpmd:.4g} N (2 ranks - 1 rank {d_ranks:.4g} N); '
          f'identical to the spawned resume: {same_as_spawned}')
    differ = [s for s in lw if s <= step and on_mpmd.get(s) != lw[s]]
    assert same_as_spawned, 'resumed under MPMD: the loads are not those of the same checkpoint resumed spawned'
    assert hload_steps(killed[2]) == hload_steps(whole[0]) and not differ and d_mpmd <= d_ranks, \
        f'resumed under MPMD: steps {hload_steps(killed[2])}, rows up to S differing at {differ}, ' \
        f'load after S {d_mpmd} N from the run split at S against the rank count\'s {d_ranks} N'


def test_mpmd_snapshots_become_vtp(killed, on_mpmd):
    # under MPMD the particle snapshots are text dumps (include/hload_dump_mpmd.in); dump_to_vtp.py turns each into
    # a .vtp with one point per particle at the dump's position and its radius (read back here with VTK's reader)
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    out = killed[2]
    dumps = sorted(f for f in os.listdir(out) if f.startswith('particles_') and f.endswith('.dump'))
    assert dumps, f'no particle dumps under MPMD: {sorted(os.listdir(out))}'
    last = os.path.join(out, dumps[-1])
    lines = open(last).read().splitlines()
    names = next(l for l in lines if l.startswith('ITEM: ATOMS')).split()[2:]
    n = int(lines[lines.index('ITEM: NUMBER OF ATOMS') + 1])
    rows = [[float(x) for x in l.split()] for l in lines[-n:]]
    rd = vtkXMLPolyDataReader()
    rd.SetFileName(last[:-5] + '.vtp')
    rd.Update()
    poly = rd.GetOutput()
    pts = vtk_to_numpy(poly.GetPoints().GetData()) if poly.GetPoints() else []
    radius = vtk_to_numpy(poly.GetPointData().GetArray('radius')) if poly.GetPointData().GetArray('radius') else []
    ix, ir = names.index('x'), names.index('radius')
    worst = max((abs(pts[i][k] - rows[i][ix + k]) for i in range(n) for k in range(3)), default=float('inf')) \
        if len(pts) == n else float('inf')
    assert len(pts) == n and len(radius) == n and worst == 0.0 and \
        all(radius[i] == rows[i][ir] for i in range(n)), \
        f'{dumps[-1]}: {len(pts)} points and {len(radius)} radii for {n} atoms, largest position difference {worst}'


def test_new_run_under_mpmd(size, top, whole):
    # a new run with shellfe as the second application (`shellfe -partner`, waiting through the preparation for
    # the plates.in that fix shell/couple sends): the same computation as the spawned run, so every row of
    # load_displacement.csv is the uninterrupted spawned run's to all digits
    n, d_end, ck = size
    out = os.path.join(top, 'mpmd_new')
    os.makedirs(out)
    cmd = hload_cmd(out, n, d_end, *ck, '-var', 'partner', 'mpmd') + [':', '-np', '1', SHELLFE, '-partner']
    rc, text, secs = run(cmd, out, GUARD)
    print(f'new run under MPMD: {secs:.1f} s')
    assert rc == 0, f'a new run under MPMD did not end cleanly (exit {rc}):\n' + text[-2500:]
    lm, lw = hload_loads(out), whole[1]
    differ = [s for s in lw if lm.get(s) != lw[s]]
    assert hload_steps(out) == hload_steps(whole[0]) and not differ, \
        f'new run under MPMD: steps {hload_steps(out)[:3]}..., rows differing from the spawned run at {differ[:5]}'


def test_restored_partner_writes_its_own_plate_series(killed, step, resumed):
    assert os.path.exists(os.path.join(killed[0], f'plates_from_{step}.pvd')) and \
        os.path.exists(os.path.join(killed[0], 'plates.pvd')), \
        f'plates_from_{step}.pvd or plates.pvd missing: {os.listdir(killed[0])}'


# bad input (after the resumed run: they use its folder)
@pytest.fixture(scope='module')
def other_setting(size, killed, step, resumed):
    """a resume with another setting (fric 0.5): exit code, log, ERROR lines"""
    n, d_end, ck = size
    rc, text, _ = run(hload_cmd(killed[0], n, d_end, *ck, '-var', 'resume', str(step), '-var', 'fric', '0.5'),
                      killed[0], GUARD)
    return (rc,) + run_log(killed[0], text)


def test_resume_with_another_setting_stops(other_setting):
    assert other_setting[0] not in (0, None), f'a resume with fric 0.5 did not stop with an error: exit {other_setting[0]}'


def test_resume_error_names_variable_and_values(other_setting):
    rc, log, err = other_setting
    assert any('variable fric = 0.5' in l and '0.65' in l for l in err), \
        "the error does not name the variable, its value and the checkpoint's:\n" + ('\n'.join(err[-3:]) or log[-1500:])


def test_resume_point_without_checkpoint(top):
    empty = os.path.join(top, 'empty')
    os.makedirs(empty)
    r = subprocess.run([sys.executable, RESUME_POINT, empty], capture_output=True, text=True)
    assert r.returncode == 2 and 'no complete checkpoint' in r.stderr, \
        f'resume_point.py without a checkpoint: exit {r.returncode}, {r.stderr}'


def test_resume_with_plates_rigid_refused(size, killed, step, resumed):
    n, d_end, ck = size
    rc, text, _ = run(hload_cmd(killed[0], n, d_end, *ck, '-var', 'resume', str(step), '-var', 'plates', 'rigid'),
                      killed[0], GUARD)
    log, err = run_log(killed[0], text)
    assert rc not in (0, None) and any('variable plates = rigid' in l and 'allowed: shell' in l for l in err), \
        'a resume with plates rigid is not refused (the checkpoint is of plates shell):\n' + \
        ('\n'.join(err[-3:]) or log[-1500:])
