#!/usr/bin/env python3
"""A coupled in.hload run stopped by a batch system's signal during the loading (fix checkpoint `signals yes`,
doc/fix_checkpoint.md): it writes a checkpoint of the step it stops at, closes its files, shuts the shellfe partner
down and ends; resumed from that checkpoint it goes on like the same run uninterrupted.

Runs (N particles Toyoura x36, head travel D_END, plates shell, head guided, a checkpoint every CKPT steps):
  whole     1 DEM rank, uninterrupted;
  term      as `whole`; at a random moment after its first checkpoint inside the loading, SIGTERM to mpirun alone,
            as a batch system or `kill` does to a job's launcher (mpirun passes it on to lmp and the partner after
            its odls_base_sigkill_timeout, then kills what is left); then resumed in its folder;
  split     as `whole` without checkpoints, its loading as two runs split at the stop step: the scale of a run
            boundary (run_hload_resume.py says why it is the reference);
  usr1      2 DEM ranks; SIGUSR1 to mpirun (which forwards it at once; SLURM's --signal and PBS send it before the
            time limit), so the two ranks see it at different moments and must agree on one stop step; then resumed
            on 2 ranks.
Checks, for `term` and `usr1`:
  * the run stops by itself: its log ends with fix checkpoint's line naming the signal and the step S, the
    checkpoint of step S is complete (no .tmp left), the partner printed its shutdown summary, mpirun's exit
    status is not 0;
  * nothing written is lost: load_displacement.csv ends with a whole row and has every output row up to S;
  * term: its rows are `whole`'s to all digits (the signal handling does not touch the run);
  * the resumed run ends cleanly with exactly the uninterrupted run's steps, none lost or repeated;
  * term, resumed: rows up to S are `whole`'s; after S the load is no farther from `whole` than `split`'s is.
usage: run_hload_signal.py N D_END CKPT   (lmp, shellfe, mpiexec from DSPILE_LMP / DSPILE_SHELLFE / DSPILE_MPIEXEC)
"""
import os
import random
import re
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
from dspile_checks import SRC, arguments, check, exit_code, hload_cmd, read_csv, run, run_hload  # noqa: E402

ARGS = arguments(__doc__, ('n', {'type': int}), ('d_end', {'type': float}), ('ckpt', {'type': int}))
GUARD = 600.0
RESUME_POINT = os.path.join(SRC, 'scripts', 'resume_point.py')
STOP_LINE = re.compile(r'fix checkpoint: run stopped by (SIG\w+) at step (\d+), after its checkpoint (\S+);')


def loads(out):
    return {int(r['step']): r['load_N'] for r in read_csv(os.path.join(out, 'load_displacement.csv'))}


def steps_in_file(out):
    with open(os.path.join(out, 'load_displacement.csv')) as f:
        return [int(l.split(',')[0]) for l in f if l[:1].isdigit()]


def stop_by_signal(out, np, signo, rnd):
    """Starts the run in out on np ranks, sends signo to mpirun (only) a random 0-1 s after the first checkpoint
    inside the loading; returns (mpirun's exit status, screen text, seconds from the signal to the end)."""
    os.makedirs(out)
    cmd = hload_cmd(out, ARGS.n, ARGS.d_end, '-var', 'ckpt_every', str(ARGS.ckpt), np=np)
    p = subprocess.Popen(cmd, cwd=out, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
    delay, t0, first, sent = rnd.uniform(0.0, 1.0), time.time(), None, None
    ck = os.path.join(out, 'checkpoint')
    while p.poll() is None and time.time() - t0 < GUARD:
        n_ck = len([f for f in os.listdir(ck) if f.endswith('.restart')]) if os.path.isdir(ck) else 0
        # the first checkpoint is the loading's first step: wait for the next one, so that S is inside the loading
        if first is None and n_ck >= 2:
            first = time.time()
        if first is not None and time.time() - first >= delay:
            sent = time.time()
            p.send_signal(signo)  # p is mpirun
            break
        time.sleep(0.05)
    text = p.communicate(timeout=GUARD)[0].decode(errors='replace')
    print(f'     {os.path.basename(out)}: {signal.Signals(signo).name} to mpirun {delay:.2f} s after the first '
          f'checkpoint inside the loading; mpirun ended {time.time() - (sent or t0):.1f} s later (rc {p.returncode})')
    return p.returncode, text, sent is not None


def check_stopped(tag, out, rc, text, sent, signame, reference=None):
    """The checks of a stopped run; returns the stop step S or None."""
    log = open(os.path.join(out, 'log.lammps'), errors='replace').read()
    m = STOP_LINE.search(log)
    if not check(f'{tag}: the signal reached the run during the loading, and the run stopped by itself',
                 sent and rc not in (0, None) and m is not None and m.group(1) == signame,
                 ('' if sent else f'no signal sent: the run ended or took {GUARD:.0f} s before its second checkpoint; ')
                 + f'rc {rc}; log ends: {log[-800:]}'):
        return None
    step = int(m.group(2))
    ck = os.path.join(out, 'checkpoint')
    check(f'{tag}: the log ends with the stop line (everything before it flushed)',
          log.rstrip().splitlines()[-1].startswith('fix checkpoint: run stopped by'), log[-400:])
    check(f'{tag}: the checkpoint of the stop step is complete, no .tmp left',
          os.path.exists(os.path.join(ck, f'hload_{step}.restart')) and m.group(3).endswith(f'hload_{step}.restart')
          and not any(f.endswith('.tmp') for f in os.listdir(ck)), os.listdir(ck))
    check(f'{tag}: the shellfe partner was shut down by the DEM side (its summary line)',
          re.search(r'shellfe partner: \d+ exchanges', text) is not None, text[-1500:])
    raw = open(os.path.join(out, 'load_displacement.csv')).read()
    got = steps_in_file(out)
    check(f'{tag}: load_displacement.csv ends with a whole row and holds every output row up to the stop step',
          raw.endswith('\n') and got == [s for s in steps_in_file(reference or out) if s <= step] and got[-1] <= step,
          f'last rows {got[-3:]} (stop at {step})')
    return step


def resume(tag, out, np, step):
    r = subprocess.run([sys.executable, RESUME_POINT, out], capture_output=True, text=True)
    if not check(f'{tag}: resume_point.py picks the stop step\'s checkpoint', r.returncode == 0 and
                 int(r.stdout.split()[-1]) == step, r.stdout + r.stderr):
        return False
    rc, text, secs = run(hload_cmd(out, ARGS.n, ARGS.d_end, '-var', 'ckpt_every', str(ARGS.ckpt), '-var', 'resume',
                                   str(step), np=np), out, GUARD)
    print(f'     {tag} resumed from step {step}: {secs:.1f} s')
    return check(f'{tag}: the resumed run ends cleanly', rc == 0, text[-2500:])


def main():
    top = tempfile.mkdtemp(prefix='hload_signal_')
    rnd = random.Random()
    whole, rc, text = run_hload('whole', top, ARGS.n, ARGS.d_end, '-var', 'ckpt_every', str(ARGS.ckpt), guard=GUARD)
    if not check('uninterrupted run ends cleanly', rc == 0, text[-2000:]):
        return exit_code()
    lw = loads(whole)

    # SIGTERM to mpirun, 1 DEM rank
    term = os.path.join(top, 'term')
    rc, text, sent = stop_by_signal(term, 1, signal.SIGTERM, rnd)
    step = check_stopped('SIGTERM', term, rc, text, sent, 'SIGTERM', reference=whole)
    if step is None:
        return exit_code()
    lt = loads(term)
    check('SIGTERM: the rows written before the stop are the uninterrupted run\'s, to all digits',
          all(lt[s] == lw[s] for s in lt), '')
    if resume('SIGTERM', term, 1, step):
        lk = loads(term)
        check('SIGTERM, resumed: the uninterrupted run\'s steps, none lost or repeated',
              steps_in_file(term) == steps_in_file(whole), f'{steps_in_file(term)} vs {steps_in_file(whole)}')
        check('SIGTERM, resumed: rows up to the stop step are the uninterrupted run\'s, to all digits',
              all(lk.get(s) == lw[s] for s in lw if s <= step), '')
        ls0 = int(float(next(l.split()[3] for l in open(os.path.join(term, 'checkpoint', 'loading.vars'))
                             if l.startswith('variable ls0 '))))
        split, rc, text = run_hload('split', top, ARGS.n, ARGS.d_end, '-var', 'ckpt_every', '0', '-var',
                                    'load_split', str(step - ls0), guard=GUARD)
        if check('the run split at the stop step ends cleanly', rc == 0, text[-2000:]):
            lsp = loads(split)
            after = [s for s in lw if s > step]
            d_resume = max(abs(lk.get(s, float('inf')) - lw[s]) for s in after) if after else 0.0
            d_boundary = max(abs(lsp.get(s, float('inf')) - lw[s]) for s in after) if after else 0.0
            print(f'     largest load difference after step {step}: resumed - uninterrupted {d_resume:.4g} N; '
                  f'split - uninterrupted {d_boundary:.4g} N (load at the end {lw[max(lw)]:.4g} N)')
            check('SIGTERM, resumed: after the stop no farther from the uninterrupted run than a run boundary moves it',
                  d_resume <= d_boundary, f'{d_resume} > {d_boundary}')

    # SIGUSR1 to mpirun, 2 DEM ranks: forwarded at once, each rank may see it at another step
    usr1 = os.path.join(top, 'usr1')
    rc, text, sent = stop_by_signal(usr1, 2, signal.SIGUSR1, rnd)
    step2 = check_stopped('SIGUSR1, 2 ranks', usr1, rc, text, sent, 'SIGUSR1', reference=whole)
    if step2 is not None and resume('SIGUSR1, 2 ranks', usr1, 2, step2):
        check('SIGUSR1, 2 ranks, resumed: the uninterrupted run\'s steps, none lost or repeated',
              steps_in_file(usr1) == steps_in_file(whole), f'{steps_in_file(usr1)}')
    return exit_code()


if __name__ == '__main__':
    sys.exit(main())
