#!/usr/bin/env python3
"""Finds the newest complete checkpoint of a horizontal loading run and cuts its CSV files there, so that the
resumed run (in.hload -var resume S, doc/checkpoints.md) continues them without a lost or a repeated row.

usage: resume_point.py OUT       prints S, the step of the newest complete checkpoint in OUT/checkpoint

A checkpoint is complete when OUT/checkpoint/hload_S.restart exists (fix checkpoint renames it when it is whole)
and the loading stage's loading.vars and loading.settings do (include/hload_checkpoint.in writes them first).
load_displacement.csv, centre_stress.csv and specimen_stress.csv keep
their title and the rows of steps <= S; the newline after the last kept row goes, because the resumed run's
`fix print ... append ... title ""` begins with one. Exit status 2 (and a message naming the folder) if there
is no complete checkpoint.
"""
import argparse
import glob
import os
import re
import sys

CSV_FILES = ('load_displacement.csv', 'centre_stress.csv', 'specimen_stress.csv')


def newest_checkpoint(out):
    steps = []
    for f in glob.glob(os.path.join(out, 'checkpoint', 'hload_*.restart')):
        m = re.fullmatch(r'hload_(\d+)\.restart', os.path.basename(f))
        if m and all(os.path.exists(os.path.join(out, 'checkpoint', f'loading.{e}')) for e in ('vars', 'settings')):
            steps.append(int(m.group(1)))
    return max(steps) if steps else None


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
    ap.add_argument('out', help='the run\'s output folder (in.hload -var out)')
    a = ap.parse_args()
    step = newest_checkpoint(a.out)
    if step is None:
        print(f'ERROR: resume_point.py: no complete checkpoint in {os.path.join(a.out, "checkpoint")} '
              '(hload_S.restart with loading.vars and loading.settings); allowed: the output folder of a run '
              'that wrote checkpoints (in.hload ckpt_every > 0, plates shell, head guided)', file=sys.stderr)
        return 2
    for name in CSV_FILES:
        path = os.path.join(a.out, name)
        if os.path.exists(path):
            kept, dropped = cut_csv(path, step)
            print(f'resume_point.py: {name}: {kept} rows to step {step} kept, {dropped} after it dropped',
                  file=sys.stderr)
    print(step)
    return 0


if __name__ == '__main__':
    sys.exit(main())
