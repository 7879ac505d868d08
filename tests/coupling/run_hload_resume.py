#!/usr/bin/env python3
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
            restart 2 -> 1 ranks.
Checks:
  * checkpoints do not change the run: `whole` = `single` to all digits (load_displacement.csv);
  * resume_point.py finds a complete checkpoint and cuts the CSVs there; the resumed run ends cleanly;
  * load_displacement.csv of the resumed run has exactly the steps of `whole` (no row lost or repeated) and its
    rows up to the checkpoint are `whole`'s, to all digits;
  * after S the load differs from `whole`'s by no more than `split`'s does (largest difference over the rows):
    resuming perturbs the run no more than a run boundary in the same process does;
  * resumed on 2 ranks: ends cleanly with the same rows, and after S its load is no farther from `whole` than the
    run boundary and the rank count together move it (the sum of the two largest differences); resumed on 1 rank
    from the 2-rank run's checkpoint: the same, against `ranks2`;
  * the restored partner writes its own plate series (plates_from_S.pvd) and the first series stays;
  * bad input: a resume with another setting (fric) is refused naming the variable, its value and the
    checkpoint's; resume_point.py on a folder without checkpoints stops with a message; a resume with plates
    rigid is refused (the checkpoint is of plates shell; a run with plates rigid or head particles writes none).
usage: run_hload_resume.py N D_END CKPT   (lmp, shellfe, mpiexec from DSPILE_LMP / DSPILE_SHELLFE / DSPILE_MPIEXEC)
"""
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
from dspile_checks import (SRC, arguments, check, exit_code, hload_cmd, read_csv, run, run_hload,  # noqa: E402
                           run_log)

ARGS = arguments(__doc__, ('n', {'type': int}), ('d_end', {'type': float}), ('ckpt', {'type': int}))
GUARD = 600.0
RESUME_POINT = os.path.join(SRC, 'scripts', 'resume_point.py')


def loads(out):
    return {int(r['step']): r['load_N'] for r in read_csv(os.path.join(out, 'load_displacement.csv'))}


def steps_in_file(out):
    with open(os.path.join(out, 'load_displacement.csv')) as f:
        return [int(l.split(',')[0]) for l in f if l[:1].isdigit()]


def main():
    top = tempfile.mkdtemp(prefix='hload_resume_')
    ck = ['-var', 'ckpt_every', str(ARGS.ckpt)]
    whole, rc, text = run_hload('whole', top, ARGS.n, ARGS.d_end, *ck, guard=GUARD)
    if not check('uninterrupted run with checkpoints ends cleanly', rc == 0, text[-2000:]):
        return exit_code()
    single, rc, text = run_hload('single', top, ARGS.n, ARGS.d_end, '-var', 'ckpt_every', '0', guard=GUARD)
    if not check('uninterrupted run without checkpoints ends cleanly', rc == 0, text[-2000:]):
        return exit_code()
    lw, ls_ = loads(whole), loads(single)
    check('checkpoints do not change the run: with and without them the same loads, to all digits', lw == ls_,
          f'{len(lw)} vs {len(ls_)} rows')
    n_ck = len([f for f in os.listdir(os.path.join(whole, 'checkpoint')) if f.endswith('.restart')])
    check('the uninterrupted run keeps its two newest checkpoints', n_ck == 2, os.listdir(os.path.join(whole, 'checkpoint')))

    # the killed run: SIGKILL to the process group at a random moment after the first checkpoint is complete
    killed = os.path.join(top, 'killed')
    os.makedirs(killed)
    rnd = random.Random()
    delay = rnd.uniform(0.0, 1.0)
    p = subprocess.Popen(hload_cmd(killed, ARGS.n, ARGS.d_end, *ck), cwd=killed, stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL, start_new_session=True)
    t0, first = time.time(), None
    while p.poll() is None and time.time() - t0 < GUARD:
        cks = [f for f in os.listdir(os.path.join(killed, 'checkpoint'))] if os.path.isdir(
            os.path.join(killed, 'checkpoint')) else []
        # (the first checkpoint is the loading's first step: wait for the next one, so that S is inside the loading)
        if first is None and len([f for f in cks if f.endswith('.restart')]) >= 2:
            first = time.time()
        if first is not None and time.time() - first >= delay:
            os.killpg(p.pid, signal.SIGKILL)
            break
        time.sleep(0.05)
    p.wait()
    done = 'horizontal loading done' in open(os.path.join(killed, 'log.lammps'), errors='replace').read()
    print(f'     killed {delay:.2f} s after the first checkpoint inside the loading (rc {p.returncode})')
    if not check('the run was killed during the loading', p.returncode != 0 and not done, f'rc {p.returncode}'):
        return exit_code()
    on2 = os.path.join(top, 'on2ranks')
    shutil.copytree(killed, on2)
    r = subprocess.run([sys.executable, RESUME_POINT, killed], capture_output=True, text=True)
    if not check('resume_point.py finds the newest complete checkpoint', r.returncode == 0, r.stderr):
        return exit_code()
    step = int(r.stdout.split()[-1])
    print(f'     resuming from step {step}')
    rc, text, secs = run(hload_cmd(killed, ARGS.n, ARGS.d_end, *ck, '-var', 'resume', str(step)), killed, GUARD)
    print(f'     resumed run: {secs:.1f} s')
    if not check('the resumed run ends cleanly', rc == 0, text[-2500:]):
        return exit_code()
    lk = loads(killed)
    check('no row lost or repeated: the resumed file has the uninterrupted run\'s steps',
          steps_in_file(killed) == steps_in_file(whole), f'{steps_in_file(killed)} vs {steps_in_file(whole)}')
    before = [s for s in lw if s <= step]
    check('rows up to the checkpoint are the uninterrupted run\'s, to all digits',
          all(lk.get(s) == lw[s] for s in before), '')
    ls0 = int(float(next(l.split()[3] for l in open(os.path.join(killed, 'checkpoint', 'loading.vars'))
                         if l.startswith('variable ls0 '))))
    split, rc, text = run_hload('split', top, ARGS.n, ARGS.d_end, '-var', 'ckpt_every', '0', '-var', 'load_split',
                                str(step - ls0), guard=GUARD)
    if not check('the run split at the checkpoint step ends cleanly', rc == 0, text[-2000:]):
        return exit_code()
    lsp = loads(split)
    after = [s for s in lw if s > step]
    d_resume = max(abs(lk.get(s, float('inf')) - lw[s]) for s in after) if after else 0.0
    d_boundary = max(abs(lsp.get(s, float('inf')) - lw[s]) for s in after) if after else 0.0
    print(f'     largest load difference after step {step}: resumed - uninterrupted {d_resume:.4g} N; '
          f'split at {step} - uninterrupted {d_boundary:.4g} N (load at the end {lw[max(lw)]:.4g} N)')
    check('after the checkpoint the resumed load is no farther from the uninterrupted one than a run boundary moves it',
          d_resume <= d_boundary, f'{d_resume} > {d_boundary}')

    # a restart on another rank count: the same checkpoint resumed on 2 DEM ranks
    ranks2, rc, text = run_hload('ranks2', top, ARGS.n, ARGS.d_end, *ck, guard=GUARD, np=2)
    ok2 = check('the uninterrupted run on 2 ranks ends cleanly', rc == 0, text[-2000:])
    lr2 = loads(ranks2) if ok2 else {}
    d_ranks = max(abs(lr2.get(s, float('inf')) - lw[s]) for s in after) if after and ok2 else 0.0
    subprocess.run([sys.executable, RESUME_POINT, on2], capture_output=True, text=True)
    rc, text, secs = run(hload_cmd(on2, ARGS.n, ARGS.d_end, *ck, '-var', 'resume', str(step), np=2), on2, GUARD)
    print(f'     resumed on 2 ranks: {secs:.1f} s')
    if ok2 and check('the checkpoint of a 1-rank run resumes on 2 ranks', rc == 0, text[-2500:]):
        l2 = loads(on2)
        check('resumed on 2 ranks: the uninterrupted run\'s steps, none lost or repeated',
              steps_in_file(on2) == steps_in_file(whole), f'{steps_in_file(on2)}')
        d_on2 = max(abs(l2.get(s, float('inf')) - lw[s]) for s in after) if after else 0.0
        print(f'     after step {step}: resumed on 2 ranks - uninterrupted {d_on2:.4g} N; 2 ranks - 1 rank, '
              f'uninterrupted: {d_ranks:.4g} N; run boundary {d_boundary:.4g} N')
        check('resumed on 2 ranks: no farther from the uninterrupted run than a run boundary and the rank count',
              d_on2 <= d_boundary + d_ranks, f'{d_on2} > {d_boundary} + {d_ranks}')

    # a restart 2 -> 1 ranks: ranks2's checkpoint before its last one, resumed on 1 rank
    if ok2:
        on1 = os.path.join(top, 'on1rank')
        shutil.copytree(ranks2, on1)
        cks = sorted(int(f[6:-8]) for f in os.listdir(os.path.join(on1, 'checkpoint')) if f.endswith('.restart'))
        os.remove(os.path.join(on1, 'checkpoint', f'hload_{cks[-1]}.restart'))
        r = subprocess.run([sys.executable, RESUME_POINT, on1], capture_output=True, text=True)
        s1 = int(r.stdout.split()[-1]) if r.returncode == 0 else None
        rc, text, secs = run(hload_cmd(on1, ARGS.n, ARGS.d_end, *ck, '-var', 'resume', str(s1)), on1, GUARD)
        print(f'     the 2-rank run resumed on 1 rank from step {s1}: {secs:.1f} s')
        if check('the checkpoint of a 2-rank run resumes on 1 rank', rc == 0 and s1 is not None, text[-2500:]):
            l1 = loads(on1)
            after1 = [s for s in lr2 if s > s1]
            d_on1 = max(abs(l1.get(s, float('inf')) - lr2[s]) for s in after1) if after1 else 0.0
            print(f'     after step {s1}: resumed on 1 rank - 2-rank uninterrupted {d_on1:.4g} N')
            check('resumed on 1 rank: the 2-rank run\'s steps, and no farther from it than a run boundary and the rank '
                  'count', steps_in_file(on1) == steps_in_file(ranks2) and d_on1 <= d_boundary + d_ranks,
                  f'{d_on1} > {d_boundary} + {d_ranks}')
    check('the restored partner writes its own plate series, the first one stays',
          os.path.exists(os.path.join(killed, f'plates_from_{step}.pvd')) and
          os.path.exists(os.path.join(killed, 'plates.pvd')), os.listdir(killed))

    # bad input
    rc, text, _ = run(hload_cmd(killed, ARGS.n, ARGS.d_end, *ck, '-var', 'resume', str(step), '-var', 'fric', '0.5'),
                      killed, GUARD)
    log, err = run_log(killed, text)
    check('a resume with another setting stops with an error', rc not in (0, None), f'rc {rc}')
    check('the error names the variable, its value and the checkpoint\'s',
          any('variable fric = 0.5' in l and '0.65' in l for l in err), '\n'.join(err[-3:]) or log[-1500:])
    empty = os.path.join(top, 'empty')
    os.makedirs(empty)
    r = subprocess.run([sys.executable, RESUME_POINT, empty], capture_output=True, text=True)
    check('resume_point.py without a checkpoint stops with a message', r.returncode == 2 and 'no complete checkpoint'
          in r.stderr, r.stderr)
    rc, text, _ = run(hload_cmd(killed, ARGS.n, ARGS.d_end, *ck, '-var', 'resume', str(step), '-var', 'plates',
                                'rigid'), killed, GUARD)
    log, err = run_log(killed, text)
    check('a resume with plates rigid is refused (the checkpoint is of plates shell)', rc not in (0, None) and
          any('variable plates = rigid' in l and 'allowed: shell' in l for l in err), '\n'.join(err[-3:]) or log[-1500:])
    return exit_code()


if __name__ == '__main__':
    sys.exit(main())
