"""The coupled horizontal loading test does not depend on the DEM rank count beyond DEM's statistical scatter.

Runs inputs/in.hload with shellfe plates on a small specimen (N particles of the Toyoura PSD scaled 36x, heads
pushed d_end): seed A on 1 DEM rank, and five seeds (A to E) on 2 ranks. A rank count changes the order of the
force sums, so the 1-rank run parts from the 2-rank run of the same seed as another seed would: it must lie in the
99 % prediction interval of the 2-rank seeds, |L1 - mean| <= t(0.995, n - 1) s sqrt(1 + 1/n) (n = 5 seeds,
s = their sample standard deviation; both averaged over the last half of the output points).
(The first version compared with 3 s of three seeds: a sample standard deviation of three values is too uncertain
for a 3-sigma band, and it failed in CI with a 1-rank load inside the seeds' range of the earlier run.)

With --more-ranks 4,8 seed A also runs on those rank counts (oversubscribed on a 2-core machine), and each must
lie in the same interval (bench/hload_ranks.sh; CTest runs 1 and 2 only).

usage: python3 -m pytest run_hload_ranks.py [--particles N (800)] [--d-end m (0.002)] [--more-ranks R[,R]]
       (lmp, shellfe, mpiexec, sources from DSPILE_*)
"""
import math
import os

import pytest
from scipy.stats import t as student_t

from dspile_checks import HLOAD_TEST_SETUP, LMP, SHELLFE, SRC, MPIEXEC, need, option, read_csv, run as run_guarded

SEEDS = {'A': 32452843, 'B': 49979687, 'C': 67867967, 'D': 15485863, 'E': 86028121}   # primes > 10000 (LIGGGHTS)
GUARD = 600.0


def run(tag, seed, ranks, top, n, d_end):
    out = os.path.join(top, tag)
    os.makedirs(out)
    cmd = MPIEXEC + ['-np', str(ranks), need(LMP, 'DSPILE_LMP'), '-in', os.path.join(SRC, 'inputs', 'in.hload'),
                     '-log', 'log.lammps', '-screen', '/dev/null', '-var', 'inputs', os.path.join(SRC, 'inputs'),
                     '-var', 'out', out, '-var', 'N', n, '-var', 'psd', 'toyoura_psd_x36', '-var', 'seed', str(seed),
                     '-var', 'd_end', d_end, '-var', 'n_out', '20', '-var', 'n_vtk', '1',
                     '-var', 'shellfe', need(SHELLFE, 'DSPILE_SHELLFE')] + HLOAD_TEST_SETUP
    rc, text, seconds = run_guarded(cmd, out, GUARD)
    print(f'{tag}: seed {seed}, {ranks} rank(s): {seconds:.1f} s')
    log = os.path.join(out, 'log.lammps')
    assert rc == 0, f'{tag} did not end cleanly (exit {rc}):\n' + (
        text[-2000:] + open(log, errors='replace').read()[-2000:] if os.path.exists(log) else text[-2000:])
    return [(r['head_disp_mm'], r['load_N']) for r in read_csv(os.path.join(out, 'load_displacement.csv'))]


@pytest.fixture(scope='module')
def scatter(request, tmp_path_factory):
    """seed A on 1 DEM rank against the seeds A to E on 2: mean over the last half of the output points of the
    seeds' sample standard deviation s and of |1 rank - mean of the seeds| d"""
    n_part = option(request.config, 'particles') or '800'
    d_end = option(request.config, 'd_end') or '0.002'
    more = [int(r) for r in (option(request.config, 'more_ranks') or '').split(',') if r.strip()]
    top = str(tmp_path_factory.mktemp('hload_ranks'))
    runs = {'A1': run('A1', SEEDS['A'], 1, top, n_part, d_end)}
    for k in SEEDS:
        runs[k + '2'] = run(k + '2', SEEDS[k], 2, top, n_part, d_end)
    for r in more:
        runs[f'A{r}'] = run(f'A{r}', SEEDS['A'], r, top, n_part, d_end)
    seeds = [k + '2' for k in SEEDS]
    n_s = len(seeds)
    n = min(len(v) for v in runs.values())
    idx = range(n // 2, n)
    spread, diff = [], []
    for i in idx:
        vals = [runs[k][i][1] for k in seeds]
        m = sum(vals) / n_s
        spread.append(math.sqrt(sum((x - m) ** 2 for x in vals) / (n_s - 1)))
        diff.append(abs(runs['A1'][i][1] - m))
    s, d = sum(spread) / len(spread), sum(diff) / len(diff)
    limit = student_t.ppf(0.995, n_s - 1) * s * math.sqrt(1 + 1 / n_s)
    end = runs['A2'][n - 1][0]
    print(f'load at {end:.2f} mm: ' + ', '.join(f'{k} {v[n - 1][1]:.2f} N' for k, v in runs.items()))
    print(f'mean over the last half: seed scatter s = {s:.3f} N, |1 rank - mean of the seeds| = {d:.3f} N, '
          f'99 % prediction limit {limit:.3f} N')
    # the other rank counts, measured the same way
    others = {}
    for r in more:
        others[r] = sum(abs(runs[f'A{r}'][i][1] - sum(runs[k][i][1] for k in seeds) / n_s) for i in idx) / len(idx)
        print(f'|{r} ranks - mean of the seeds| = {others[r]:.3f} N')
    return s, d, limit, others


def test_the_seeds_scatter(scatter):
    assert scatter[0] > 0, f'the seeds do not scatter: s = {scatter[0]}'


def test_1_rank_within_prediction_interval_of_2_rank_seeds(scatter):
    s, d, limit, _ = scatter
    assert d <= limit, f'1 DEM rank outside the 99 % prediction interval of the 2-rank seeds: {d:.3f} N > {limit:.3f} N'


def test_more_ranks_within_prediction_interval_of_2_rank_seeds(scatter):
    s, _, limit, others = scatter
    if not others:
        pytest.skip('no --more-ranks given (bench/hload_ranks.sh gives 4,8)')
    out = {r: d for r, d in others.items() if d > limit}
    assert not out, 'DEM rank counts outside the 99 % prediction interval of the 2-rank seeds: ' + \
        ', '.join(f'{r} ranks {d:.3f} N' for r, d in out.items()) + f' > {limit:.3f} N'
