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

usage: python3 -m pytest run_interval_convergence.py   (lmp, shellfe, mpiexec, sources from the DSPILE_* environment)
"""
import math
import os

import pytest

from dspile_checks import LMP, SHELLFE, SRC, MPIEXEC, need, read_csv, run as run_guarded

INPUT = os.path.join(SRC, 'tests', 'coupling', 'in.interval_convergence')
EVERY = [200, 100, 50, 25, 5]   # DEM steps per exchange; the last one is the reference
HLOAD_EVERY = 50                # hload_plates_shell.in couple_every
GUARD = 600.0                   # [s] a run that does not end by then hangs


def run(every, top):
    out = os.path.join(top, f'every_{every}')
    os.makedirs(out)
    cmd = MPIEXEC + ['-np', '1', need(LMP, 'DSPILE_LMP'), '-in', INPUT, '-log', os.path.join(out, 'log.lammps'),
                     '-screen', '/dev/null', '-var', 'every', str(every), '-var', 'shellfe',
                     need(SHELLFE, 'DSPILE_SHELLFE'), '-var', 'out', out]
    rc, text, seconds = run_guarded(cmd, out, GUARD)
    print(f'every {every}: {seconds:.1f} s')
    assert rc == 0, f'every {every}: run did not end cleanly (exit {rc}):\n' + text[-2000:]
    return {int(r['step']): (r['head_disp_mm'], r['load_N']) for r in read_csv(os.path.join(out, 'load.csv'))}


@pytest.fixture(scope='module')
def curves(tmp_path_factory):
    """the load curve of each interval of EVERY, the common output steps (> 0) and the finest run's largest load"""
    top = str(tmp_path_factory.mktemp('interval_convergence'))
    curves = {e: run(e, top) for e in EVERY}
    ref = curves[EVERY[-1]]
    steps = sorted(set.intersection(*(set(v) for v in curves.values())))
    steps = [s for s in steps if s > 0]
    print(f'{len(steps)} common outputs; load at {ref[steps[-1]][0]:.2f} mm: ' +
          ', '.join(f'every {e}: {curves[e][steps[-1]][1]:.3f} N' for e in EVERY))
    return curves, steps, max(abs(ref[s][1]) for s in steps)


@pytest.fixture(scope='module')
def err(curves):
    """e(N) = RMS(load_N - load_finest) / max|load_finest| for every interval but the finest"""
    curves, steps, scale = curves
    ref = curves[EVERY[-1]]
    e = {}
    for every in EVERY[:-1]:
        e[every] = math.sqrt(sum((curves[every][s][1] - ref[s][1]) ** 2 for s in steps) / len(steps)) / scale
        print(f'e({every}) = {e[every]:.3e}')
    return e


COARSE_TO_FINE = EVERY[:-1]


def test_grains_push_back(curves):
    curves, steps, _ = curves
    final = curves[EVERY[-1]][steps[-1]][1]
    assert final > 0, f'the grains do not push back: final load {final} N'


def test_error_falls_as_the_interval_shrinks(err):
    assert all(err[a] > err[b] for a, b in zip(COARSE_TO_FINE, COARSE_TO_FINE[1:])), f'e does not fall: {err}'


def test_observed_order_at_least_half(err):
    order = math.log(err[COARSE_TO_FINE[-2]] / err[COARSE_TO_FINE[-1]]) / math.log(
        COARSE_TO_FINE[-2] / COARSE_TO_FINE[-1])
    print(f'observed order between every {COARSE_TO_FINE[-2]} and {COARSE_TO_FINE[-1]}: {order:.2f}')
    assert order >= 0.5, f'observed order {order:.2f}, wanted >= 0.5'


def test_error_at_hload_interval_below_5_percent(err):
    assert err[HLOAD_EVERY] < 0.05, f'e({HLOAD_EVERY}) = {err[HLOAD_EVERY]:.3e}, wanted below 5 % of the load'
