#!/usr/bin/env python3
"""Several in.triaxial runs of one model (different packings) against the paper and the measured Toyoura test:
mean and +-2 sigma band of the stress ratio and the volumetric strain, and a table of the peak and large-strain
friction angles per packing.

usage: plot_triaxial_set.py --label NAME --out PREFIX RUN_DIR [RUN_DIR ...] [--measured data/toyoura_...csv]
  each RUN_DIR holds triaxial.csv (inputs/in.triaxial); writes PREFIX.png and PREFIX.md and prints the table.
"""
import argparse
import math
import os
import statistics

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

from plot_triaxial import col, finish_axes, friction_angle, plot_measured, read_csv, summary  # noqa: E402

PAPER_PEAK_DEG, PAPER_RESIDUAL_DEG = 42.0, 27.0  # source paper, section 3.2 (PFC 6, Table 1 parameters)


def porosity_at_start(rows):
    return float(rows[0]['porosity'])


def on_grid(eps, values, grid):
    """Linear interpolation of one run's curve onto a common strain grid (the runs' rows differ slightly)."""
    out, j = [], 0
    for g in grid:
        while j + 1 < len(eps) and eps[j + 1] < g:
            j += 1
        if j + 1 >= len(eps) or g < eps[0]:
            out.append(math.nan)
            continue
        t = (g - eps[j]) / (eps[j + 1] - eps[j]) if eps[j + 1] != eps[j] else 0.0
        out.append(values[j] + t * (values[j + 1] - values[j]))
    return out


def mean_band(curves):
    mean, lo, hi = [], [], []
    for vals in zip(*curves):
        v = [x for x in vals if not math.isnan(x)]
        m = statistics.mean(v) if v else math.nan
        s = statistics.stdev(v) if len(v) > 1 else 0.0
        mean.append(m)
        lo.append(m - 2 * s)
        hi.append(m + 2 * s)
    return mean, lo, hi


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('runs', nargs='+')
    ap.add_argument('--label', required=True)
    ap.add_argument('--out', required=True)
    ap.add_argument('--measured')
    ap.add_argument('--separate', action='store_true',
                    help='runs of different models: one labelled curve each, no mean or band')
    args = ap.parse_args()

    rows_md = ['| packing | porosity at start | peak angle [deg] | strain at peak [%] | large-strain angle [deg] '
               '(last fifth) | eps_v at end [%] |', '|---|---|---|---|---|---|']
    grid = [0.05 * i for i in range(1, 601)]
    sr_curves, ev_curves, peaks, residuals, names = [], [], [], [], []
    for d in args.runs:
        rows = read_csv(os.path.join(d, 'triaxial.csv'))
        eps, sr, ev = col(rows, 'eps_a_pct'), col(rows, 'stress_ratio'), col(rows, 'eps_v_pct')
        s = summary(eps, sr)
        peaks.append(s['peak_phi_deg'])
        residuals.append(s['residual_phi_deg'])
        sr_curves.append(on_grid(eps, sr, grid))
        ev_curves.append(on_grid(eps, ev, grid))
        name = os.path.basename(os.path.normpath(d))
        if name == 'ours':  # bench/peer_yade/run_peer.sh layout: seed_<S>/ours
            name = os.path.basename(os.path.dirname(os.path.normpath(d)))
        names.append(f'{name} (porosity {porosity_at_start(rows):.3f})')
        rows_md.append(f"| {name} | {porosity_at_start(rows):.4f} | "
                       f"{s['peak_phi_deg']:.2f} | {s['peak_eps_pct']:.2f} | {s['residual_phi_deg']:.2f} "
                       f"(to {s['max_eps_pct']:.1f} %) | {ev[-1]:.2f} |")

    def ms(v):
        return (statistics.mean(v), statistics.stdev(v) if len(v) > 1 else 0.0)
    pm, ps = ms(peaks)
    rm, rs = ms(residuals)
    if not args.separate:
        rows_md.append(f'| mean +- 2 sigma | | {pm:.2f} +- {2 * ps:.2f} | | {rm:.2f} +- {2 * rs:.2f} | |')
    rows_md.append(f'| paper (PFC 6) | | {PAPER_PEAK_DEG:.0f} | | {PAPER_RESIDUAL_DEG:.0f} | |')

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.5, 7.5), sharex=True)
    for curves, ax in ((sr_curves, a1), (ev_curves, a2)):
        if args.separate:
            for c, name in zip(curves, names):
                ax.plot(grid, c, lw=1.2, label=name)
            continue
        for c in curves:
            ax.plot(grid, c, color='b', lw=0.5, alpha=0.4)
        m, lo, hi = mean_band(curves)
        ax.fill_between(grid, lo, hi, color='b', alpha=0.15, lw=0)
        ax.plot(grid, m, 'b-', label=f'{args.label}: mean of {len(curves)} packings, band 2 sigma')
    plot_measured(a1, a2, args.measured)
    for phi, ls, name in ((PAPER_PEAK_DEG, '--', 'paper peak'), (PAPER_RESIDUAL_DEG, ':', 'paper residual')):
        r = (1 + math.sin(math.radians(phi))) / (1 - math.sin(math.radians(phi)))
        a1.axhline(r, color='r', ls=ls, lw=0.9, label=f'{name} {phi:.0f} deg (PFC 6)')
    a1.set_ylabel('stress ratio  $\\sigma_1/\\sigma_3$')
    title = args.label if args.separate else (f'{args.label}: peak {pm:.1f} $\\pm$ {2 * ps:.1f}$^\\circ$, '
                                              f'large-strain {rm:.1f}$^\\circ$')
    a1.set_title(title, fontsize=10)
    a1.legend(fontsize=7)
    finish_axes(fig, a1, a2)
    fig.savefig(args.out + '.png', dpi=130)
    with open(args.out + '.md', 'w') as f:
        f.write('\n'.join(rows_md) + '\n')
    print('\n'.join(rows_md))


if __name__ == '__main__':
    main()
