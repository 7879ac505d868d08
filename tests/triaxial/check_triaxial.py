#!/usr/bin/env python3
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
"""
import os
import statistics
import sys

from scipy.stats import t as student_t

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
from dspile_checks import LMP, arguments, check, exit_code, need, read_csv, run_lmp  # noqa: E402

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


def main():
    arguments(__doc__)
    need(LMP, 'DSPILE_LMP')
    feats = {}
    for seed in SEEDS:
        out = f'tx_np1_{seed}'
        run_lmp('in.triaxial', out, ranks=1, N=N, seed=seed, eps_end=EPS_END, n_vtk=2, fric_prep=FRIC_PREP)
        feats[(1, seed)] = features(read_csv(os.path.join(out, 'triaxial.csv')))
    # the first seed's packing, sheared again from its data file on 1 and on 2 ranks
    packing = os.path.abspath(os.path.join(f'tx_np1_{SEEDS[0]}', 'packing.data'))
    for ranks in (1, 2):
        out = f'tx_read_np{ranks}'
        run_lmp('in.triaxial', out, ranks=ranks, N=N, prepare='read', packing=packing, eps_end=EPS_END, n_vtk=2)
        feats[(ranks, 'read')] = features(read_csv(os.path.join(out, 'triaxial.csv')))
    # a packing prepared on 2 ranks, with in.triaxial's preparation friction
    run_lmp('in.density', 'density_np2', ranks=2, N=N, seed=SEEDS[0], fric_prep=FRIC_PREP)
    n0_np2 = read_rows_density(os.path.join('density_np2', 'density.csv'))
    for key, f in feats.items():
        tag = f'np{key[0]} {"packing read" if key[1] == "read" else "seed " + str(key[1])}'
        print(tag, {k: round(v, 4) for k, v in f.items()})
        check(f'{tag}: stress ratio above 2', f['peak_sr'] > 2.0, f"peak {f['peak_sr']:.3f}", show=True)
        check(f'{tag}: contracts first', f['max_contraction_pct'] > 0.0 and f['eps_at_max_contraction'] > 0.1,
              f"max contraction {f['max_contraction_pct']:.3f} % at eps_a {f['eps_at_max_contraction']:.2f} %", show=True)
        check(f'{tag}: then dilates', f['end_ev_pct'] < f['max_contraction_pct'] - 0.2,
              f"eps_v {f['end_ev_pct']:.3f} % at the end vs {f['max_contraction_pct']:.3f} % at most", show=True)
        check(f'{tag}: lateral stress held at 50 kPa within 2 %', f['sigma3_dev'] < 0.02,
              f"max deviation {100 * f['sigma3_dev']:.2f} %", show=True)
    for name in ('peak_sr', 'end_sr'):
        vals = [feats[(1, s)][name] for s in SEEDS]
        sd = statistics.stdev(vals)
        a, b = feats[(1, 'read')][name], feats[(2, 'read')][name]
        check(f'same packing on 1 and 2 ranks: {name} within 2 packing-to-packing sd', abs(a - b) <= 2.0 * sd,
              f'1 rank {a:.4f}, 2 ranks {b:.4f}, packing sd {sd:.4f} from {[round(v, 4) for v in vals]}', show=True)
    vals = [feats[(1, s)]['n0'] for s in SEEDS]
    mean, sd = statistics.mean(vals), statistics.stdev(vals)
    half = student_t.ppf(0.995, len(vals) - 1) * sd   # two-sided 99 % * (1.0 + 1.0 / len(vals)) ** 0.5
    check('2-rank preparation: porosity inside the 99 % prediction interval of 1-rank packings',
          abs(n0_np2 - mean) <= half, f'2 ranks {n0_np2:.4f}, 1 rank {mean:.4f} +- {half:.4f}', show=True)
    return exit_code()


def read_rows_density(path):
    """in.density appends rows without a header: fric_prep,rfric,porosity,coordination,p_kPa,N,seed."""
    return read_csv(path, fieldnames=DENSITY_COLUMNS)[-1]['porosity']


if __name__ == '__main__':
    sys.exit(main())
