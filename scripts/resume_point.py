#!/usr/bin/env python3
"""Finds the newest complete checkpoint of a horizontal loading run and prepares its resumption
(doc/checkpoints.md).

usage: resume_point.py OUT             prints S, the step of the newest complete checkpoint in OUT/checkpoint
       resume_point.py --lmp-vars OUT  prints the lmp arguments that resume it: `-var resume S` (a checkpoint of
                                       the loading) or `-var resume_prep S` (of the preparation)

A checkpoint of the loading is complete when OUT/checkpoint/hload_S.restart exists (fix checkpoint renames it when
it is whole) and the loading stage's loading.vars and loading.settings do (include/hload_checkpoint.in writes them
first). They count only if they are not older than preparation.settings: a new run writes that file when its
preparation starts, so loading files older than it are an earlier run's. For a loading checkpoint,
load_displacement.csv, centre_stress.csv and specimen_stress.csv keep their title and the rows of steps <= S; the
newline after the last kept row goes, because the resumed run's `fix print ... append ... title ""` begins with one.

A checkpoint of the preparation is complete when OUT/checkpoint/prep_S.restart exists with preparation.settings
and the runs' log prep_runs.txt (include/hload_prep_checkpoint.in) holds the run S lies in. The loading's
checkpoints come later, so one of them is taken if there is any. For a preparation checkpoint this script writes
OUT/checkpoint/prep_resume_S.in: the stage and the loop values of that run, which in.hload reads
(include/hload_prep_box_restored.in). The CSV files are written only from the end of the preparation on: a
resumed preparation writes them anew.

Exit status 2 (and a message naming the folder) if there is no complete checkpoint.
"""
import argparse
import glob
import os
import re
import sys

CSV_FILES = ('load_displacement.csv', 'centre_stress.csv', 'specimen_stress.csv')


def restart_steps(ck, prefix):
    """the steps of ck/PREFIX_S.restart files"""
    steps = []
    for f in glob.glob(os.path.join(ck, prefix + '_*.restart')):
        m = re.fullmatch(re.escape(prefix) + r'_(\d+)\.restart', os.path.basename(f))
        if m:
            steps.append(int(m.group(1)))
    return sorted(steps)


def newest_loading_checkpoint(ck):
    files = [os.path.join(ck, f'loading.{e}') for e in ('vars', 'settings')]
    if not all(os.path.exists(f) for f in files):
        return None
    prep_settings = os.path.join(ck, 'preparation.settings')
    if os.path.exists(prep_settings) and os.path.getmtime(files[1]) < os.path.getmtime(prep_settings):
        return None   # an earlier run's loading: this run has not reached its own
    steps = restart_steps(ck, 'hload')
    return steps[-1] if steps else None


def prep_runs(ck):
    """the runs' log: (first, last, stage, increment, prep_size, top_homothetic, ps0) per line, in order"""
    runs = []
    path = os.path.join(ck, 'prep_runs.txt')
    if not os.path.exists(path):
        return runs
    with open(path, errors='replace') as f:
        for line in f:
            w = line.split()
            if len(w) != 7 or line.startswith('#') or w[2] not in ('growth', 'confinement'):
                continue
            try:
                runs.append((int(w[0]), int(w[1]), w[2], int(w[3]), w[4], int(w[5]), int(w[6])))
            except ValueError:
                continue
    return runs


def run_of(runs, step):
    """the run a checkpoint of this step lies in: first < step <= last (the last such line: a resumed
    preparation logs its runs again after those of the run it resumes)"""
    found = [r for r in runs if r[0] < step <= r[1]]
    return found[-1] if found else None


def newest_prep_checkpoint(ck):
    if not os.path.exists(os.path.join(ck, 'preparation.settings')):
        return None, None
    runs = prep_runs(ck)
    for step in reversed(restart_steps(ck, 'prep')):
        r = run_of(runs, step)
        if r:
            return step, r
    return None, None


def write_prep_resume(ck, step, run):
    first, last, stage, inc, size, top, ps0 = run
    lines = [f'# the preparation resumed from its checkpoint of step {step}: the state of its run from step {first} '
             f'to {last} (scripts/resume_point.py, from prep_runs.txt)']
    if stage == 'growth':
        lines += ['variable prep_stage equal 1', f'variable prep_resume_to equal {last}',
                  f'variable prep_grow_to equal {last}', f'variable prep_gi equal {inc}',
                  f'variable prep_size equal {size}']
    else:
        lines += ['variable prep_stage equal 2', f'variable prep_resume_to equal {last}',
                  f'variable prep_resume_i equal {inc}', f'variable prep_resume_top equal {top}',
                  f'variable prep_resume_ps0 equal {ps0}']
    path = os.path.join(ck, f'prep_resume_{step}.in')
    with open(path + '.tmp', 'w') as f:
        f.write('\n'.join(lines) + '\n')
    os.replace(path + '.tmp', path)


def cut_csv(path, step):
    """Keeps the title and the rows of steps <= step; returns (rows kept, rows dropped)."""
    with open(path, errors='replace') as f:
        lines = [l.rstrip('\n') for l in f]
    kept, dropped = [], 0
    for l in lines:
        first = l.split(',', 1)[0].strip()
        if first.isdigit() and int(first) > step:
            dropped += 1
        elif l.strip():
            kept.append(l)
    tmp = path + '.tmp'
    with open(tmp, 'w') as f:
        f.write('\n'.join(kept))   # no newline at the end: the resumed run's empty title line ends the last row
    os.replace(tmp, path)
    return len(kept) - 1, dropped


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--lmp-vars', action='store_true',
                    help='print `-var resume S` or `-var resume_prep S` instead of S')
    ap.add_argument('out', help='the run\'s output folder (in.hload -var out)')
    a = ap.parse_args()
    ck = os.path.join(a.out, 'checkpoint')
    step = newest_loading_checkpoint(ck)
    var = 'resume'
    if step is None:
        step, run = newest_prep_checkpoint(ck)
        var = 'resume_prep'
        if step is None:
            print(f'ERROR: resume_point.py: no complete checkpoint in {ck} (hload_S.restart with loading.vars and '
                  'loading.settings, or prep_S.restart with preparation.settings and its run in prep_runs.txt); '
                  'allowed: the output folder of a run that wrote checkpoints (in.hload ckpt_every > 0; the '
                  'loading: plates shell, head guided)', file=sys.stderr)
            return 2
        write_prep_resume(ck, step, run)
        print(f'resume_point.py: the preparation\'s checkpoint of step {step}, in its {run[2]} run from step '
              f'{run[0]} to {run[1]}', file=sys.stderr)
    else:
        for name in CSV_FILES:
            path = os.path.join(a.out, name)
            if os.path.exists(path):
                kept, dropped = cut_csv(path, step)
                print(f'resume_point.py: {name}: {kept} rows to step {step} kept, {dropped} after it dropped',
                      file=sys.stderr)
    print(f'-var {var} {step}' if a.lmp_vars else step)
    return 0


if __name__ == '__main__':
    sys.exit(main())
