#!/usr/bin/env python3
"""Numbers of a horizontal loading run against the paper's goals (doc/reference.md section 5, issue text in
results/hload/README.md): load at 1, 2, 4, 6, 10, 15 mm; the slopes 0-3 mm and 3-6 mm (linear = within 15 %);
the specimen before loading (the last row at head displacement 0 of centre_stress.csv and specimen_stress.csv);
the centre stresses during loading.

usage: summarize.py OUT_DIR [--markdown LABEL]
"""
import argparse
import csv
import os

import numpy as np


def table(path):
    with open(path) as f:
        rows = list(csv.DictReader(l for l in f if not l.startswith('#')))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def at(t, key, x, xkey='head_disp_mm'):
    """Linear interpolation in the loading rows (head displacement > 0, plus the last row at 0)."""
    xs, ys = t[xkey], t[key]
    start = np.nonzero(xs > 0)[0]
    k0 = max(start[0] - 1, 0) if len(start) else 0
    return float(np.interp(x, xs[k0:], ys[k0:]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('out')
    ap.add_argument('--markdown', metavar='LABEL', help='print one markdown table row of loads, labelled LABEL')
    a = ap.parse_args()
    ld = table(os.path.join(a.out, 'load_displacement.csv'))
    marks = [1, 2, 4, 6, 10, 15]
    loads = [at(ld, 'load_N', x) for x in marks]
    s03 = (at(ld, 'load_N', 3.0) - at(ld, 'load_N', 0.0)) / 3.0
    s36 = (at(ld, 'load_N', 6.0) - at(ld, 'load_N', 3.0)) / 3.0
    if a.markdown:
        print(f'| {a.markdown} | ' + ' | '.join(f'{v:.1f}' for v in loads) + f' | {s03:.2f} / {s36:.2f} |')
        return 0
    print('load (N) at ' + ', '.join(f'{x} mm {v:.1f}' for x, v in zip(marks, loads)))
    print(f'slope 0-3 mm {s03:.2f} N/mm, 3-6 mm {s36:.2f} N/mm, ratio {s36 / s03:.3f} (linear: 0.85-1.15)')
    cs = table(os.path.join(a.out, 'centre_stress.csv'))
    k0 = np.nonzero(cs['head_disp_mm'] == 0)[0]
    if len(k0):
        k = k0[-1]
        print(f'centre before loading (kPa): xx {cs["sigma_xx_kPa"][k]:.2f} yy {cs["sigma_yy_kPa"][k]:.2f} '
              f'zz {cs["sigma_zz_kPa"][k]:.2f} (goal 47.5-52.5), porosity {cs["porosity"][k]:.4f}')
    sp = os.path.join(a.out, 'specimen_stress.csv')
    if os.path.exists(sp):
        ss = table(sp)
        k = np.nonzero(ss['head_disp_mm'] == 0)[0][-1]
        for tag, name in (('sphere_q1', '1/4 height'), ('sphere_mid', '1/2 height'), ('sphere_q3', '3/4 height'),
                          ('whole', 'whole specimen'), ('wall', 'walls')):
            keys = [f'{tag}_{c}_kPa' for c in ('xx', 'yy', 'zz')] if tag != 'wall' else \
                ['wall_x_kPa', 'wall_y_kPa', 'wall_z_kPa']
            print(f'  {name:15s} ' + ' '.join(f'{ss[q][k]:6.2f}' for q in keys) + ' kPa (xx yy zz)')
    for x in (0.1, 2.5, 5.0, 7.5, 10.0, 15.0):
        print(f'centre at {x:4.1f} mm: ' + ' '.join(f'{at(cs, q, x):6.2f}' for q in
                                                   ('sigma_xx_kPa', 'sigma_yy_kPa', 'sigma_zz_kPa')) + ' kPa')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
