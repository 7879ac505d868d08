#!/usr/bin/env python3
"""Compare in.triaxial (dspile / LIGGGHTS) with its YADE peer over several packings (independent-code check).

    python3 compare.py RUNDIR [--label TEXT]

RUNDIR holds one folder per packing, seed_<S>/ours/triaxial.csv and seed_<S>/yade/triaxial.csv (as
run_peer.sh writes them). Writes into RUNDIR:
  compare.png  stress ratio and volumetric strain against axial strain, both codes: mean over the packings
               (line), mean +- 2 sigma (band), each packing (thin line);
  compare.md   the table: peak angle, strain at peak, mobilised angle and eps_v at 10/15/20/30 % (those reached),
               mean +- 2 sigma over the packings for each code, the difference of the means, and whether it is
               within the packing scatter (|difference| <= 2 sigma_p, sigma_p the pooled standard deviation of
               one packing's value, sqrt((s_ours^2 + s_yade^2) / 2)); also the paired difference (same packing,
               both codes) per packing;
  compare.json the same numbers.
sigma is the sample standard deviation over the packings (n - 1); with one packing there is no scatter and
the verdict is "n/a".
"""
import argparse
import csv
import glob
import json
import math
import os
import sys

CODES = ('ours', 'yade')
NAMES = {'ours': 'dspile (LIGGGHTS)', 'yade': 'YADE'}
STRAINS = (10.0, 15.0, 20.0, 30.0)


def load(path):
    """-> dict of lists: eps_a, phi, ratio, eps_v (percent, degrees); rows sorted by eps_a"""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError('%s: no rows' % path)
    for col in ('eps_a_pct', 'stress_ratio', 'phi_mob_deg', 'eps_v_pct'):
        if col not in rows[0]:
            raise ValueError('%s: no column %s' % (path, col))
    d = {'eps_a': [], 'ratio': [], 'phi': [], 'eps_v': []}
    for r in rows:
        try:
            vals = [float(r[c]) for c in ('eps_a_pct', 'stress_ratio', 'phi_mob_deg', 'eps_v_pct')]
        except ValueError:
            continue
        if any(math.isnan(v) for v in vals):
            continue
        for k, v in zip(('eps_a', 'ratio', 'phi', 'eps_v'), vals):
            d[k].append(v)
    order = sorted(range(len(d['eps_a'])), key=lambda i: d['eps_a'][i])
    return {k: [v[i] for i in order] for k, v in d.items()}


def interp(xs, ys, x, tol=1e-9):
    """linear interpolation; the end values up to tol beyond the ends; None further out"""
    if not xs or x < xs[0] - tol or x > xs[-1] + tol:
        return None
    if x >= xs[-1]:
        return ys[-1]
    for i in range(1, len(xs)):
        if xs[i] >= x:
            x0, x1 = xs[i - 1], xs[i]
            t = 0.0 if x1 == x0 else (x - x0) / (x1 - x0)
            return ys[i - 1] + t * (ys[i] - ys[i - 1])
    return ys[-1]


def stats(v):
    """mean, sample std (None for one value)"""
    v = [x for x in v if x is not None]
    if not v:
        return None, None
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, None
    return m, math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))


def end_tol(eps_max):
    """how far short of a strain a curve may end and still give its value there: in.triaxial's last row can be up
    to one output interval (1/300 of the run) before eps_end"""
    return 0.005 * eps_max


def measures(d, eps_max):
    """per-curve numbers: peak angle and its strain, angle and eps_v at STRAINS"""
    i = max(range(len(d['phi'])), key=lambda k: d['phi'][k])
    out = {'phi_peak_deg': d['phi'][i], 'eps_at_peak_pct': d['eps_a'][i]}
    tol = end_tol(eps_max)
    for e in STRAINS:
        if e <= eps_max + tol:
            out['phi_%g_deg' % e] = interp(d['eps_a'], d['phi'], e, tol)
            out['eps_v_%g_pct' % e] = interp(d['eps_a'], d['eps_v'], e, tol)
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('rundir')
    ap.add_argument('--label', default='', help='text for the figure title and the table heading')
    a = ap.parse_args(argv)
    seeds = sorted(os.path.basename(p)[5:] for p in glob.glob(os.path.join(a.rundir, 'seed_*')))
    data = {c: {} for c in CODES}
    for s in seeds:
        for c in CODES:
            p = os.path.join(a.rundir, 'seed_' + s, c, 'triaxial.csv')
            if os.path.exists(p):
                data[c][s] = load(p)
    pairs = [s for s in seeds if s in data['ours'] and s in data['yade']]
    if not pairs:
        print('compare.py: no packing in %s has both ours/triaxial.csv and yade/triaxial.csv' % a.rundir)
        return 1
    # the common strain range: what every curve of both codes reached
    eps_max = min(data[c][s]['eps_a'][-1] for c in CODES for s in pairs)
    meas = {c: {s: measures(data[c][s], eps_max) for s in pairs} for c in CODES}
    keys = ['phi_peak_deg', 'eps_at_peak_pct'] + [k for e in STRAINS for k in ('phi_%g_deg' % e, 'eps_v_%g_pct' % e)
                                                 if k in meas['ours'][pairs[0]]]
    table = []
    for k in keys:
        row = {'quantity': k}
        for c in CODES:
            row[c + '_values'] = [meas[c][s][k] for s in pairs]
            row[c + '_mean'], row[c + '_std'] = stats(row[c + '_values'])
        row['diff_of_means'] = row['yade_mean'] - row['ours_mean']
        if row['ours_std'] is not None:
            sp = math.sqrt(0.5 * (row['ours_std'] ** 2 + row['yade_std'] ** 2))
            row['sigma_p'] = sp
            row['agree_2sigma'] = abs(row['diff_of_means']) <= 2.0 * sp + 1e-9 * (1.0 + abs(row['ours_mean']))
        else:
            row['sigma_p'], row['agree_2sigma'] = None, None
        row['paired_diff'] = [meas['yade'][s][k] - meas['ours'][s][k] for s in pairs]
        table.append(row)

    # ---------- table ----------
    labels = {'phi_peak_deg': 'peak angle [deg]', 'eps_at_peak_pct': 'axial strain at peak [%]'}
    for e in STRAINS:
        labels['phi_%g_deg' % e] = 'angle at %g %% [deg]' % e
        labels['eps_v_%g_pct' % e] = 'eps_v at %g %% [%%]' % e

    def pm(m, s):
        return ('%.2f' % m) + ('' if s is None else ' +- %.2f' % (2 * s))

    lines = ['%s: %d packings (seeds %s), common strain range 0 .. %.2f %%' %
             (a.label or a.rundir, len(pairs), ' '.join(pairs), eps_max), '',
             'mean +- 2 sigma over the packings; agree = |YADE - ours| <= 2 sigma_p (pooled packing scatter); '
             'paired = YADE - ours on the same packing', '',
             '| quantity | dspile (LIGGGHTS) | YADE | YADE - ours | 2 sigma_p | agree | paired, per packing |',
             '|---|---|---|---|---|---|---|']
    for r in table:
        lines.append('| %s | %s | %s | %+.2f | %s | %s | %s |' % (
            labels[r['quantity']], pm(r['ours_mean'], r['ours_std']), pm(r['yade_mean'], r['yade_std']),
            r['diff_of_means'], '-' if r['sigma_p'] is None else '%.2f' % (2 * r['sigma_p']),
            'n/a' if r['agree_2sigma'] is None else ('yes' if r['agree_2sigma'] else '**no**'),
            ' '.join('%+.2f' % v for v in r['paired_diff'])))
    at_end = [c + ' ' + s for c in CODES for s in pairs
              if meas[c][s]['eps_at_peak_pct'] >= data[c][s]['eps_a'][-1] - 1e-9]
    if at_end:
        lines += ['', 'NOTE: the peak is at the end of the common strain range for %s: the curve still rises there, '
                  'so the "peak" is only a lower bound.' % ', '.join(at_end)]
    text = '\n'.join(lines) + '\n'
    with open(os.path.join(a.rundir, 'compare.md'), 'w') as f:
        f.write(text)
    with open(os.path.join(a.rundir, 'compare.json'), 'w') as f:
        json.dump({'seeds': pairs, 'eps_max_pct': eps_max, 'table': table,
                   'per_packing': meas}, f, indent=1)
    print(text)

    # ---------- figure ----------
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
    except ImportError:
        print('compare.py: no matplotlib, no figure (use /usr/bin/python3, see scripts/env.sh)')
        return 0
    n_grid = 301
    eps_min = max(data[c][s]['eps_a'][0] for c in CODES for s in pairs)   # ours' first row is one interval in
    grid = [eps_min + (eps_max - eps_min) * i / (n_grid - 1) for i in range(n_grid)]
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.8))
    colors = {'ours': 'tab:blue', 'yade': 'tab:red'}
    for c in CODES:
        for qi, q in enumerate(('ratio', 'eps_v')):
            curves = [[interp(data[c][s]['eps_a'], data[c][s][q], e) for e in grid] for s in pairs]
            mean, lo, hi = [], [], []
            for j in range(n_grid):
                m, sd = stats([cv[j] for cv in curves])
                mean.append(m)
                lo.append(m - 2 * sd if sd is not None else m)
                hi.append(m + 2 * sd if sd is not None else m)
            for cv in curves:
                ax[qi].plot(grid, cv, color=colors[c], lw=0.5, alpha=0.5)
            ax[qi].fill_between(grid, lo, hi, color=colors[c], alpha=0.2, lw=0)
            ax[qi].plot(grid, mean, color=colors[c], lw=2,
                        label='%s, mean of %d (band: +-2 sigma)' % (NAMES[c], len(pairs)))
    ax[0].set_ylabel('stress ratio sigma1 / sigma3')
    ax[1].set_ylabel('volumetric strain eps_v [%] (contraction +)')
    for x in ax:
        x.set_xlabel('axial strain eps_a [%]')
        x.grid(alpha=0.3)
        x.legend(fontsize=8)
    fig.suptitle((a.label + ': ' if a.label else '') + 'in.triaxial against YADE on the same packings')
    fig.tight_layout()
    fig.savefig(os.path.join(a.rundir, 'compare.png'), dpi=120)
    print('compare.py: wrote %s' % os.path.join(a.rundir, 'compare.png'))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
