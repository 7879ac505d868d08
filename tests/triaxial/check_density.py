#!/usr/bin/env python3
"""Density test (inputs/in.density) on a small packing, against the behaviour the source paper reports
(section 3.2, Figure 4) and granular-packing physics:
- frictionless isotropic compression gives a dense random packing: porosity near 0.33-0.36 (paper: "around
  0.33"; random close packing of near-monodisperse spheres: 0.36, Scott & Kilgour 1969);
- a higher preparation friction gives a looser packing (porosity rises monotonically);
- the stress reached is the 50 kPa target within 1 %.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
from dspile_checks import LMP, arguments, check, exit_code, need, read_csv, run_lmp  # noqa: E402

N = 400
FRICTIONS = [0.0, 0.1, 0.3]


def main():
    arguments(__doc__)
    need(LMP, 'DSPILE_LMP')
    out = 'density'
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, 'density.csv'), 'w') as f:
        f.write('fric_prep,rfric,porosity,coordination,p_kPa,N,seed\n')
    for fr in FRICTIONS:
        run_lmp('in.density', out, ranks=1, N=N, fric_prep=fr, rfric=0.2)
    rows = sorted(read_csv(os.path.join(out, 'density.csv')), key=lambda r: r['fric_prep'])
    n = [r['porosity'] for r in rows]
    check('frictionless preparation: dense random packing', 0.31 <= n[0] <= 0.37, f'porosity {n[0]:.4f}', show=True)
    check('porosity rises with preparation friction', all(a < b for a, b in zip(n, n[1:])),
          ', '.join(f"{r['fric_prep']:g}: {r['porosity']:.4f}" for r in rows), show=True)
    for r in rows:
        check(f"fric {r['fric_prep']:g}: 50 kPa reached within 1 %", abs(r['p_kPa'] / 50.0 - 1) < 0.01,
              f"{r['p_kPa']:.3f} kPa", show=True)
    return exit_code()


if __name__ == '__main__':
    sys.exit(main())
