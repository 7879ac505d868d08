#!/usr/bin/env python3
"""Runs of one model (several packings of in.triaxial or in.triaxial_walls) against the measured Toyoura test:
the closure set-up's four features (peak angle, strain at peak, angle at the end of the stress-ratio data, largest
dilatancy rate) as mean +- 2 sigma over the packings, and a weighted RMS per channel.

The weighted RMS of a channel is sqrt(mean(((model - data) / s)^2)) over the data points, the model being the mean
of the packings interpolated at the point's strain, and
    s^2 = s_data^2 + (slope * s_x)^2 + s_packing^2
with the digitising uncertainties of the data file's header (stress ratio 0.05, volumetric strain 0.15 %, axial
strain 0.1 %), the slope of the mean model curve there, and the packings' standard deviation at that strain (one
packing's scatter, not the mean's). 1 means "within the data's and one specimen's uncertainty". This is a plain
reading written for results/triaxial/README.md, not the closure tool's chi2 (doc/closure.md), whose noise model
differs in detail.

usage: compare_measured.py --measured data/toyoura_triaxial_49kPa_dense.csv RUN_DIR [RUN_DIR ...]
"""
import argparse
import csv
import math
import os
import statistics

S_SR, S_EV, S_X = 0.05, 0.15, 0.1  # data file header: digitised stress ratio, eps_v [%], axial strain [%]


def angle(r):
    return math.degrees(math.asin((r - 1.0) / (r + 1.0)))


def read_run(d):
    rows = list(csv.DictReader(open(os.path.join(d, 'triaxial.csv'))))
    return ([float(r['eps_a_pct']) for r in rows], [float(r['stress_ratio']) for r in rows],
            [float(r['eps_v_pct']) for r in rows], float(rows[0]['porosity']))


def interp(x, xs, ys):
    for i in range(1, len(xs)):
        if xs[i] >= x:
            t = (x - xs[i - 1]) / (xs[i] - xs[i - 1])
            return ys[i - 1] + t * (ys[i] - ys[i - 1])
    return ys[-1]


def features(eps, sr, ev, x_end):
    i = max(range(len(sr)), key=lambda k: sr[k])
    # largest dilatancy rate -d eps_v / d eps_a over 1 % of axial strain (the data's own spacing is about 0.5 %)
    dil = max(-(interp(e + 1.0, eps, ev) - interp(e, eps, ev)) for e in eps if e + 1.0 <= eps[-1])
    return {'peak angle [deg]': angle(sr[i]), 'strain at peak [%]': eps[i],
            f'angle at {x_end:g} % [deg]': angle(interp(x_end, eps, sr)), 'largest dilatancy rate [-]': dil}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('runs', nargs='+')
    ap.add_argument('--measured', required=True)
    args = ap.parse_args()
    data = [r for r in csv.DictReader(l for l in open(args.measured) if not l.startswith('#'))]
    sr_pts = [(float(r['eps_a_pct']), float(r['sr'])) for r in data if r['sr']]
    ev_pts = [(float(r['eps_a_pct']), float(r['eps_v_pct'])) for r in data if r['eps_v_pct']]
    x_end = max(x for x, _ in sr_pts)
    runs = [read_run(d) for d in args.runs]
    # the data's own features, from its points
    de = [x for x, _ in sr_pts]
    dsr = [y for _, y in sr_pts]
    dev_e = [x for x, _ in ev_pts]
    dev_v = [y for _, y in ev_pts]
    meas = features(de, dsr, [interp(x, dev_e, dev_v) for x in de], x_end)
    per_run = [features(e, s, v, x_end) for e, s, v, _ in runs]
    print(f'porosity at start: {", ".join(f"{p:.4f}" for *_, p in runs)}')
    print('| quantity | measured | model, mean +- 2 sigma over the packings |')
    print('|---|---|---|')
    for k in meas:
        vals = [f[k] for f in per_run]
        sd = statistics.stdev(vals) if len(vals) > 1 else 0.0
        print(f'| {k} | {meas[k]:.2f} | {statistics.mean(vals):.2f} +- {2 * sd:.2f} |')
    for name, pts, col, s_y in (('stress ratio', sr_pts, 1, S_SR), ('volumetric strain', ev_pts, 2, S_EV)):
        terms = []
        for x, y in pts:
            if x == 0.0:
                continue  # the isotropic start, equal by construction
            vals = [interp(x, r[0], r[col]) for r in runs]
            m = statistics.mean(vals)
            s_pack = statistics.stdev(vals) if len(vals) > 1 else 0.0
            slope = statistics.mean((interp(x + 0.1, r[0], r[col]) - interp(x - 0.1, r[0], r[col])) / 0.2
                                    for r in runs)
            s = math.sqrt(s_y ** 2 + (slope * S_X) ** 2 + s_pack ** 2)
            terms.append(((m - y) / s) ** 2)
        print(f'weighted RMS, {name} ({len(terms)} points): {math.sqrt(sum(terms) / len(terms)):.2f}')


if __name__ == '__main__':
    main()
