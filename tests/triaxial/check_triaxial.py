"""Small triaxial test (inputs/in.triaxial, a few hundred particles) checked on physics that cannot be faked:
- the stress ratio rises above 2 (a dense frictional granular packing; the measured Toyoura value is 5.4);
- the sample first contracts, then dilates (dense sand: Fukushima & Tatsuoka 1984; doc/reference.md section 4);
- the lateral stress stays at the 50 kPa confinement (drained, servo-held);
- 1 and 2 MPI ranks agree within DEM scatter, the scatter being measured here from runs on other packings
  (other insertion seeds) on 1 rank:
  * shearing the very same packing on 1 and 2 ranks must differ by less than two packing-to-packing standard
    deviations (round-off grows chaotically in DEM, so the two runs are not identical, but they must stay much
    closer than two different packings);
  * preparing a packing on 2 ranks must land inside the 99 % prediction interval of the 1-rank packings
    (Student t with n-1 degrees of freedom: a 2-rank packing is just another realisation).
usage: python3 -m pytest check_triaxial.py   (environment: DSPILE_LMP, DSPILE_MPIEXEC); the runs are made once
(module fixture `runs`), the checks read them.
"""
import os
import statistics

import pytest
from scipy.stats import t as student_t

from dspile_checks import LMP, need, read_csv, run_lmp

N = 400
EPS_END = 0.10
SEEDS = [32452843, 15485863, 49979687]
DENSITY_COLUMNS = ['fric_prep', 'rfric', 'porosity', 'coordination', 'p_kPa', 'N', 'seed']
FRIC_PREP = 0.1   # in.triaxial's default (porosity 0.387, Dr 90 %)


def features(rows):
    sr = [r['stress_ratio'] for r in rows]
    ev = [r['eps_v_pct'] for r in rows]
    i_c = max(range(len(ev)), key=lambda i: ev[i])  # largest contraction (compression positive)
    return {'peak_sr': max(sr), 'end_sr': sum(sr[-20:]) / len(sr[-20:]), 'max_contraction_pct': ev[i_c],
            'eps_at_max_contraction': rows[i_c]['eps_a_pct'], 'end_ev_pct': ev[-1],
            'n0': rows[0]['porosity'],
            'sigma3_dev': max(abs(r['sigma3_kPa'] / 50.0 - 1.0) for r in rows[len(rows) // 10:])}


RUNS = [(1, seed) for seed in SEEDS] + [(1, 'read'), (2, 'read')]   # (ranks, insertion seed or packing read)


def tag(key):
    return f'np{key[0]} {"packing read" if key[1] == "read" else "seed " + str(key[1])}'


def read_rows_density(path):
    """in.density appends rows without a header: fric_prep,rfric,porosity,coordination,p_kPa,N,seed."""
    return read_csv(path, fieldnames=DENSITY_COLUMNS)[-1]['porosity']


@pytest.fixture(scope='module')
def runs(tmp_path_factory):
    """the features of every run of RUNS, and the porosity of a packing prepared on 2 ranks"""
    need(LMP, 'DSPILE_LMP')
    top = tmp_path_factory.mktemp('triaxial')
    feats = {}
    for seed in SEEDS:
        out = str(top / f'tx_np1_{seed}')
        run_lmp('in.triaxial', out, ranks=1, N=N, seed=seed, eps_end=EPS_END, n_vtk=2, fric_prep=FRIC_PREP)
        feats[(1, seed)] = features(read_csv(os.path.join(out, 'triaxial.csv')))
    # the first seed's packing, sheared again from its data file on 1 and on 2 ranks
    packing = str(top / f'tx_np1_{SEEDS[0]}' / 'packing.data')
    for ranks in (1, 2):
        out = str(top / f'tx_read_np{ranks}')
        run_lmp('in.triaxial', out, ranks=ranks, N=N, prepare='read', packing=packing, eps_end=EPS_END, n_vtk=2)
        feats[(ranks, 'read')] = features(read_csv(os.path.join(out, 'triaxial.csv')))
    # a packing prepared on 2 ranks, with in.triaxial's preparation friction
    out = str(top / 'density_np2')
    run_lmp('in.density', out, ranks=2, N=N, seed=SEEDS[0], fric_prep=FRIC_PREP)
    for key, f in feats.items():
        print(tag(key), {k: round(v, 4) for k, v in f.items()})
    return feats, read_rows_density(os.path.join(out, 'density.csv'))


@pytest.fixture(params=RUNS, ids=[tag(k).replace(' ', '_') for k in RUNS])
def run(request, runs):
    return tag(request.param), runs[0][request.param]


def test_stress_ratio_above_2(run):
    t, f = run
    assert f['peak_sr'] > 2.0, f"{t}: peak stress ratio {f['peak_sr']:.3f}, wanted above 2"


def test_contracts_first(run):
    t, f = run
    assert f['max_contraction_pct'] > 0.0 and f['eps_at_max_contraction'] > 0.1, \
        f"{t}: max contraction {f['max_contraction_pct']:.3f} % at eps_a {f['eps_at_max_contraction']:.2f} %"


def test_then_dilates(run):
    t, f = run
    assert f['end_ev_pct'] < f['max_contraction_pct'] - 0.2, \
        f"{t}: eps_v {f['end_ev_pct']:.3f} % at the end vs {f['max_contraction_pct']:.3f} % at most"


def test_lateral_stress_held_at_50kPa(run):
    t, f = run
    assert f['sigma3_dev'] < 0.02, f"{t}: lateral stress deviates up to {100 * f['sigma3_dev']:.2f} % from 50 kPa (2 % allowed)"


@pytest.mark.parametrize('name', ['peak_sr', 'end_sr'])
def test_same_packing_on_1_and_2_ranks(runs, name):
    feats = runs[0]
    vals = [feats[(1, s)][name] for s in SEEDS]
    sd = statistics.stdev(vals)
    a, b = feats[(1, 'read')][name], feats[(2, 'read')][name]
    assert abs(a - b) <= 2.0 * sd, f'same packing on 1 and 2 ranks: {name} 1 rank {a:.4f}, 2 ranks {b:.4f}, ' \
        f'more than 2 packing sd {sd:.4f} apart (from {[round(v, 4) for v in vals]})'


def test_2_rank_preparation_within_prediction_interval(runs):
    feats, n0_np2 = runs
    vals = [feats[(1, s)]['n0'] for s in SEEDS]
    mean, sd = statistics.mean(vals), statistics.stdev(vals)
    half = student_t.ppf(0.995, len(vals) - 1) * sd   # two-sided 99 % * (1.0 + 1.0 / len(vals)) ** 0.5
    assert abs(n0_np2 - mean) <= half, '2-rank preparation: porosity outside the 99 % prediction interval of ' \
        f'1-rank packings: 2 ranks {n0_np2:.4f}, 1 rank {mean:.4f} +- {half:.4f}'
