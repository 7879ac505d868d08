#!/usr/bin/env python3
"""Figure of a dspile-closure report: per channel the data, the model before and after the added effect (mean of
the packings), and below the residuals (data - model) divided by the noise sigma (data uncertainty + DEM scatter).

usage: plot_closure.py OUT_DIR   (reads closure_curves.csv, closure_residuals.csv, closure_report.json there;
                                  writes closure.png)
"""
import argparse
import csv
import json
import math
import os
import textwrap

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(l for l in f if not l.startswith('#')))


def main(out):
    curves = rows(os.path.join(out, 'closure_curves.csv'))
    resid = rows(os.path.join(out, 'closure_residuals.csv'))
    rep = json.load(open(os.path.join(out, 'closure_report.json')))
    channels = []
    for r in curves:
        if r['channel'] not in channels:
            channels.append(r['channel'])
    fig, ax = plt.subplots(2, len(channels), figsize=(5.5 * len(channels), 7), squeeze=False,
                           gridspec_kw={'height_ratios': [2, 1]})
    after_label = 'model after (%s = %s)' % (rep['effect_added'], rep['strength_fitted']) if rep['effect_added'] \
        else 'model after (no effect added)'
    for k, ch in enumerate(channels):
        a = ax[0][k]
        for kind, style, label in (('data', 'ko', 'data'), ('before', 'b-', 'model before'),
                                   ('after', 'r--', after_label)):
            xs = [float(r['x']) for r in curves if r['channel'] == ch and r['kind'] == kind]
            ys = [float(r['y']) for r in curves if r['channel'] == ch and r['kind'] == kind]
            if kind == 'after' and not rep['effect_added']:
                continue
            a.plot(xs, ys, style, ms=4, label=label)
        a.axvline(rep['compared_range_end'], color='0.7', lw=0.8)
        a.set_title(ch)
        a.set_xlabel(rep.get('abscissa', 'abscissa'))
        a.legend(fontsize=8)
        b = ax[1][k]
        pts = [r for r in resid if r['group'] == ch]
        xs = [float(r['x']) for r in pts]
        b.axhline(0, color='0.5', lw=0.8)
        for lo in (-1, 1):
            b.axhline(lo, color='0.8', lw=0.8, ls=':')
        b.plot(xs, [float(r['residual_before']) / float(r['sigma']) for r in pts], 'bo-', ms=3, label='before')
        if rep['effect_added']:
            b.plot(xs, [float(r['residual_after']) / float(r['sigma']) for r in pts], 'rs--', ms=3, label='after')
        b.set_ylabel('(data - model) / sigma')
        b.legend(fontsize=8)
    title = '%s: %s (chi2 %.3g -> %.3g, noise level %.3g)' % (
        rep['setup'], rep['verdict'], rep['chi2_before'], rep['chi2_after'], rep['noise_limit_chi2'])
    # wrapped to the figure's width (about 6.5 characters per 0.1 inch at fontsize 10)
    fig.suptitle('\n'.join(textwrap.wrap(title, int(fig.get_figwidth() * 11))), fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, 'closure.png'), dpi=110)


if __name__ == '__main__':
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('out_dir')
    main(ap.parse_args().out_dir)
