"""Density test (inputs/in.density) on a small packing, against the behaviour the source paper reports
(section 3.2, Figure 4) and granular-packing physics:
- frictionless isotropic compression gives a dense random packing: porosity near 0.33-0.36 (paper: "around
  0.33"; random close packing of near-monodisperse spheres: 0.36, Scott & Kilgour 1969);
- a higher preparation friction gives a looser packing (porosity rises monotonically);
- the stress reached is the 50 kPa target within 1 %.
usage: python3 -m pytest check_density.py   (environment: DSPILE_LMP)
"""
import os

import pytest

from dspile_checks import LMP, need, read_csv, run_lmp

N = 400
FRICTIONS = [0.0, 0.1, 0.3]


@pytest.fixture(scope='module')
def rows(tmp_path_factory):
    """in.density's rows for each preparation friction of FRICTIONS, in rising friction"""
    need(LMP, 'DSPILE_LMP')
    out = str(tmp_path_factory.mktemp('density'))
    with open(os.path.join(out, 'density.csv'), 'w') as f:
        f.write('fric_prep,rfric,porosity,coordination,p_kPa,N,seed\n')
    for fr in FRICTIONS:
        run_lmp('in.density', out, ranks=1, N=N, fric_prep=fr, rfric=0.2)
    return sorted(read_csv(os.path.join(out, 'density.csv')), key=lambda r: r['fric_prep'])


def test_frictionless_preparation_dense_random_packing(rows):
    n = rows[0]['porosity']
    assert 0.31 <= n <= 0.37, f'frictionless preparation: porosity {n:.4f}, wanted 0.31 to 0.37'


def test_porosity_rises_with_preparation_friction(rows):
    n = [r['porosity'] for r in rows]
    assert len(rows) == len(FRICTIONS) and all(a < b for a, b in zip(n, n[1:])), \
        'porosity does not rise with preparation friction: ' + ', '.join(f"{r['fric_prep']:g}: {r['porosity']:.4f}" for r in rows)


@pytest.mark.parametrize('k', range(len(FRICTIONS)), ids=[f'fric_{f:g}' for f in FRICTIONS])
def test_50kPa_reached_within_1_percent(rows, k):
    r = rows[k]
    assert abs(r['p_kPa'] / 50.0 - 1) < 0.01, f"fric {r['fric_prep']:g}: {r['p_kPa']:.3f} kPa reached, 50 kPa within 1 % wanted"
