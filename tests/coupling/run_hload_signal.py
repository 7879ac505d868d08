"""A coupled in.hload run stopped by a batch system's signal during the loading (fix checkpoint `signals yes`,
doc/fix_checkpoint.md): it writes a checkpoint of the step it stops at, closes its files, shuts the shellfe partner
down and ends; resumed from that checkpoint it goes on like the same run uninterrupted.

Runs (N particles Toyoura x36, head travel D_END, plates shell, head guided, a checkpoint every CKPT steps):
  whole     1 DEM rank, uninterrupted;
  term      as `whole`; at a random moment after its first checkpoint inside the loading, SIGTERM to mpirun alone,
            as a batch system or `kill` does to a job's launcher (mpirun passes it on to lmp and the partner after
            its odls_base_sigkill_timeout, then kills what is left); then resumed in its folder;
  split     as `whole` without checkpoints, its loading as two runs split at the stop step: what a resumed run
            must be (run_hload_resume.py says why it is the reference);
  whole2    as `whole` on 2 DEM ranks: the reference of `usr1` (a preparation on 2 ranks may take another number of
            confinement runs, so its loading starts at another step) and the scale of DEM's scatter;
  usr1      2 DEM ranks; SIGUSR1 to mpirun (which forwards it at once; SLURM's --signal and PBS send it before the
            time limit), so the two ranks see it at different moments and must agree on one stop step; then resumed
            on 2 ranks.
Checks, for `term` and `usr1`:
  * the run stops by itself: its log ends with fix checkpoint's line naming the signal and the step S, the
    checkpoint of step S is complete (no .tmp left), the partner printed its shutdown summary, mpirun's exit
    status is not 0;
  * nothing written is lost: load_displacement.csv ends with a whole row and has every output row up to S;
  * term: its rows are `whole`'s to all digits (the signal handling does not touch the run);
  * the resumed run ends cleanly with exactly the uninterrupted run's steps (on its rank count), none lost or
    repeated;
  * term, resumed: rows up to S are `whole`'s; after S its loads lie no farther from `split`'s than the rank count
    moves the run (`whole2` against `whole`, matched by row). Until 2026-12-22 the criterion was "no farther from
    `whole` than `split` is", which became a coin toss once a resumed run and the run split there were the same
    run up to round-off (doc/checkpoints.md, "Run boundaries").
usage: python3 -m pytest run_hload_signal.py --particles N --d-end D_END --ckpt-every CKPT   (lmp, shellfe, mpiexec
       from DSPILE_LMP / DSPILE_SHELLFE / DSPILE_MPIEXEC). The runs are module fixtures.
"""
import os
import random
import re
import signal
import subprocess
import sys
import time

import pytest

from dspile_checks import (SRC, hload_checkpoint_size, hload_cmd, hload_loads, hload_steps,
                          largest_load_difference, largest_row_difference, run, run_hload)

GUARD = 600.0
RESUME_POINT = os.path.join(SRC, 'scripts', 'resume_point.py')
STOP_LINE = re.compile(r'fix checkpoint: run stopped by (SIG\w+) at step (\d+), after its checkpoint (\S+);')


@pytest.fixture(scope='module')
def size(request):
    """N, d_end [m] and the checkpoint options of every run"""
    return hload_checkpoint_size(request.config)


@pytest.fixture(scope='module')
def top(tmp_path_factory):
    return str(tmp_path_factory.mktemp('hload_signal'))


@pytest.fixture(scope='module')
def whole(size, top):
    n, d_end, ck = size
    out, rc, text = run_hload('whole', top, n, d_end, *ck, guard=GUARD)
    assert rc == 0, f'uninterrupted run did not end cleanly (exit {rc}):\n' + text[-2000:]
    return out, hload_loads(out)


@pytest.fixture(scope='module')
def whole2(size, top):
    n, d_end, ck = size
    out, rc, text = run_hload('whole2', top, n, d_end, *ck, guard=GUARD, np=2)
    assert rc == 0, f'uninterrupted run on 2 ranks did not end cleanly (exit {rc}):\n' + text[-2000:]
    return out, hload_loads(out)


def reference(stopped, request):
    """the uninterrupted run on the stopped run's rank count"""
    return request.getfixturevalue('whole' if stopped.np == 1 else 'whole2')


class Stopped:
    """A run in `out` on `np` ranks to which `signo` was sent (mpirun only), a random 0-1 s after the first
    checkpoint inside the loading: mpirun's exit status, its screen text, whether the signal was sent, the log,
    and the stop line's match."""

    def __init__(self, size, out, np, signo):
        n, d_end, ck = size
        self.out, self.np, self.signame = out, np, signal.Signals(signo).name
        os.makedirs(out)
        p = subprocess.Popen(hload_cmd(out, n, d_end, *ck, np=np), cwd=out, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, start_new_session=True)
        delay, t0, first, sent = random.Random().uniform(0.0, 1.0), time.time(), None, None
        ck_dir = os.path.join(out, 'checkpoint')
        while p.poll() is None and time.time() - t0 < GUARD:
            n_ck = len([f for f in os.listdir(ck_dir) if f.startswith('hload_') and f.endswith('.restart')]) \
                if os.path.isdir(ck_dir) else 0
            # the first checkpoint is the loading's first step: wait for the next one, so S is inside the loading
            if first is None and n_ck >= 2:
                first = time.time()
            if first is not None and time.time() - first >= delay:
                sent = time.time()
                p.send_signal(signo)  # p is mpirun
                break
            time.sleep(0.05)
        self.text = p.communicate(timeout=GUARD)[0].decode(errors='replace')
        self.rc, self.sent = p.returncode, sent is not None
        print(f'     {os.path.basename(out)}: {self.signame} to mpirun {delay:.2f} s after the first checkpoint '
              f'inside the loading; mpirun ended {time.time() - (sent or t0):.1f} s later (rc {self.rc})')
        self.log = open(os.path.join(out, 'log.lammps'), errors='replace').read()
        self.match = STOP_LINE.search(self.log)
        self.step = int(self.match.group(2)) if self.match else None

    def require_stop(self):
        """The stop step; fails the test when the run did not stop by itself on the signal."""
        ok = self.sent and self.rc not in (0, None) and self.match is not None and self.match.group(1) == self.signame
        assert ok, (('' if self.sent else f'no signal sent: the run ended or took {GUARD:.0f} s before its second '
                     'checkpoint; ') + f'rc {self.rc}; the log ends:\n{self.log[-800:]}')
        return self.step


def resume(stopped, size):
    """Resumes the stopped run from its newest checkpoint on its own rank count; returns the resume point."""
    n, d_end, ck = size
    r = subprocess.run([sys.executable, RESUME_POINT, stopped.out], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    step = int(r.stdout.split()[-1])
    rc, text, secs = run(hload_cmd(stopped.out, n, d_end, *ck, '-var', 'resume', str(step), np=stopped.np),
                         stopped.out, GUARD)
    print(f'     {os.path.basename(stopped.out)} resumed from step {step}: {secs:.1f} s')
    assert rc == 0, f'the resumed run did not end cleanly (exit {rc}):\n' + text[-2500:]
    return step


@pytest.fixture(scope='module')
def term(size, top, whole):
    return Stopped(size, os.path.join(top, 'term'), 1, signal.SIGTERM)


@pytest.fixture(scope='module')
def usr1(size, top, whole):
    return Stopped(size, os.path.join(top, 'usr1'), 2, signal.SIGUSR1)


@pytest.fixture(params=['term', 'usr1'])
def stopped(request):
    """each stopped run in turn (SIGTERM on 1 rank, SIGUSR1 on 2)"""
    return request.getfixturevalue(request.param)


def test_the_run_stops_by_itself_on_the_signal(stopped):
    stopped.require_stop()


def test_the_log_ends_with_the_stop_line(stopped):
    stopped.require_stop()
    last = stopped.log.rstrip().splitlines()[-1]
    assert last.startswith('fix checkpoint: run stopped by'), f'the log ends with:\n{stopped.log[-400:]}'


def test_the_stop_steps_checkpoint_is_complete(stopped):
    step = stopped.require_stop()
    ck = os.path.join(stopped.out, 'checkpoint')
    names = os.listdir(ck)
    assert f'hload_{step}.restart' in names and stopped.match.group(3).endswith(f'hload_{step}.restart'), names
    assert not any(f.endswith('.tmp') for f in names), f'a half-written checkpoint is left: {names}'


def test_the_partner_was_shut_down_by_the_dem_side(stopped):
    stopped.require_stop()
    assert re.search(r'shellfe partner: \d+ exchanges', stopped.text), \
        f'no shutdown summary of the partner:\n{stopped.text[-1500:]}'


def test_no_row_lost_before_the_stop(stopped, request):
    whole = reference(stopped, request)
    step = stopped.require_stop()
    raw = open(os.path.join(stopped.out, 'load_displacement.csv')).read()
    got = hload_steps(stopped.out)
    assert raw.endswith('\n'), f'load_displacement.csv ends in the middle of a row: {raw[-200:]!r}'
    assert got == [s for s in hload_steps(whole[0]) if s <= step], f'last rows {got[-3:]} (stop at {step})'


def test_sigterm_rows_before_the_stop_are_the_uninterrupted_runs(term, whole):
    term.require_stop()
    lt, lw = hload_loads(term.out), whole[1]
    assert all(lt[s] == lw[s] for s in lt), 'the rows before the stop differ from the uninterrupted run\'s'


@pytest.fixture(scope='module')
def term_resumed(term, size, whole):
    step = term.require_stop()
    assert resume(term, size) == step, 'resume_point.py did not pick the stop step\'s checkpoint'
    return step, hload_loads(term.out)


@pytest.fixture(scope='module')
def usr1_resumed(usr1, size):
    step = usr1.require_stop()
    assert resume(usr1, size) == step, 'resume_point.py did not pick the stop step\'s checkpoint'
    return step


def test_sigterm_resumed_has_the_uninterrupted_runs_steps(term_resumed, term, whole):
    assert hload_steps(term.out) == hload_steps(whole[0]), f'{hload_steps(term.out)} vs {hload_steps(whole[0])}'


def test_sigterm_resumed_rows_up_to_the_stop_are_the_uninterrupted_runs(term_resumed, whole):
    step, lk = term_resumed
    lw = whole[1]
    assert all(lk.get(s) == lw[s] for s in lw if s <= step)


def test_sigterm_resumed_is_the_run_split_there(term_resumed, term, size, top, whole, whole2):
    step, lk = term_resumed
    n, d_end, _ = size
    lw = whole[1]
    ls0 = int(float(next(l.split()[3] for l in open(os.path.join(term.out, 'checkpoint', 'loading.vars'))
                         if l.startswith('variable ls0 '))))
    split, rc, text = run_hload('split', top, n, d_end, '-var', 'ckpt_every', '0', '-var', 'load_split',
                                str(step - ls0), guard=GUARD)
    assert rc == 0, f'the run split at the stop step did not end cleanly (exit {rc}):\n' + text[-2000:]
    lsp = hload_loads(split)
    after = [s for s in lw if s > step]
    d_to_split = largest_load_difference(lk, lsp, after)
    d_boundary = largest_load_difference(lsp, lw, after)
    d_ranks = largest_row_difference(whole2[0], whole[0], len(after))
    print(f'     largest load difference after step {step}: resumed - split there {d_to_split:.4g} N; split - '
          f'uninterrupted {d_boundary:.4g} N; 2 ranks - 1 rank {d_ranks:.4g} N (load at the end {lw[max(lw)]:.4g} N)')
    assert d_to_split <= d_ranks, \
        f'resumed {d_to_split} N from the run split at the stop step, farther than the rank count moves the run ' \
        f'({d_ranks} N)'


def test_sigusr1_two_ranks_resumed_has_the_uninterrupted_runs_steps(usr1_resumed, usr1, whole2):
    assert hload_steps(usr1.out) == hload_steps(whole2[0]), f'{hload_steps(usr1.out)} vs {hload_steps(whole2[0])}'
