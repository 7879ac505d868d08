#!/usr/bin/env python3
"""The coupled load curve converges as the coupling interval shrinks (the stable staggered scheme
of doc/reference.md section 7 is only trustworthy if it does).

Runs tests/coupling/in.interval_convergence (one shellfe plate pushed 2 mm into a layer of tethered grains:
deterministic, no DEM scatter) with the coupling intervals EVERY and compares each load curve (head reaction
against head displacement, at the common output steps) with the finest one. The finest interval stands in for
the limit; the measure is e(N) = RMS(load_N - load_finest) / max|load_finest|.

Checks (set before the first run, not fitted to it):
  * every run ends cleanly and the load is positive at the end (the grains push back);
  * e(N) falls monotonically as N shrinks (convergence, not a plateau or a blow-up);
  * the observed order log2(e(2N) / e(N)) over the two finest compared halvings is at least 0.5;
  * e at the interval in.hload uses (50) is below 5 % of the load.

usage: run_interval_convergence.py   (lmp, shellfe, mpiexec, sources from the DSPILE_* environment)
"""
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
from dspile_checks import LMP, SHELLFE, SRC, MPIEXEC, arguments, check, read_csv, exit_code, failures, run as run_guarded  # noqa: E402

INPUT = os.path.join(SRC, 'tests', 'coupling', 'in.interval_convergence')
EVERY = [200, 100, 50, 25, 5]   # DEM steps per exchange; the last one is the reference
HLOAD_EVERY = 50                # hload_plates_shell.in couple_every
GUARD = 600.0                   # [s] a run that does not end by then hangs


def run(every, top):
    out = os.path.join(top, f'every_{every}')
    os.makedirs(out)
    cmd = MPIEXEC + ['-np', '1', LMP, '-in', INPUT, '-log', os.path.join(out, 'log.lammps'), '-screen', '/dev/null',
                     '-var', 'every', str(every), '-var', 'shellfe', SHELLFE, '-var', 'out', out]
    rc, text, seconds = run_guarded(cmd, out, GUARD)
    print(f'     every {every}: {seconds:.1f} s')
    check(f'every {every}: run ends cleanly', rc == 0, text[-2000:])
    if rc != 0:
        return None
    return {int(r['step']): (r['head_disp_mm'], r['load_N']) for r in read_csv(os.path.join(out, 'load.csv'))}


def main():
    arguments(__doc__)
    top = tempfile.mkdtemp(prefix='interval_convergence_')
    curves = {e: run(e, top) for e in EVERY}
    if any(v is None for v in curves.values()):
        return 1
    ref = curves[EVERY[-1]]
    steps = sorted(set.intersection(*(set(v) for v in curves.values())))
    steps = [s for s in steps if s > 0]
    scale = max(abs(ref[s][1]) for s in steps)
    check('the grains push back: final load > 0', ref[steps[-1]][1] > 0, f'{ref[steps[-1]][1]}')
    print(f'     {len(steps)} common outputs; load at {ref[steps[-1]][0]:.2f} mm: ' +
          ', '.join(f'every {e}: {curves[e][steps[-1]][1]:.3f} N' for e in EVERY))
    err = {}
    for e in EVERY[:-1]:
        err[e] = math.sqrt(sum((curves[e][s][1] - ref[s][1]) ** 2 for s in steps) / len(steps)) / scale
        print(f'     e({e}) = {err[e]:.3e}')
    coarse_to_fine = EVERY[:-1]
    check('e falls as the interval shrinks', all(err[a] > err[b] for a, b in zip(coarse_to_fine, coarse_to_fine[1:])),
          str(err))
    order = math.log(err[coarse_to_fine[-2]] / err[coarse_to_fine[-1]]) / math.log(
        coarse_to_fine[-2] / coarse_to_fine[-1])
    print(f'     observed order between every {coarse_to_fine[-2]} and {coarse_to_fine[-1]}: {order:.2f}')
    check('observed order >= 0.5', order >= 0.5, f'{order:.2f}')
    check(f'e({HLOAD_EVERY}) < 5 % of the load', err[HLOAD_EVERY] < 0.05, f'{err[HLOAD_EVERY]:.3e}')
    print('PASS' if not failures else 'FAILED: ' + '; '.join(failures))
    return exit_code()


if __name__ == '__main__':
    sys.exit(main())
