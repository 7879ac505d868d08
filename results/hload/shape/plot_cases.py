#!/usr/bin/env python3
"""Load against head displacement of several in.hload runs in one figure, with the paper's description of the
experiment and its DEM (linear to about 6 mm, about 100 N at 15 mm; doc/reference.md) drawn as a band.
usage: plot_cases.py FIGURE.png OUT[=LABEL] [OUT[=LABEL] ...]"""
import argparse
import os
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
from summarize import table  # noqa: E402  (results/hload/summarize.py: the CSV reader)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('figure')
    ap.add_argument('runs', nargs='+', metavar='OUT[=LABEL]')
    a = ap.parse_args()
    fig, ax = plt.subplots(figsize=(10, 4.5))
    for run in a.runs:
        out, _, label = run.partition('=')
        t = table(os.path.join(out, 'load_displacement.csv'))
        ax.plot(t['head_disp_mm'], t['load_N'], lw=1.2, label=label or os.path.basename(out.rstrip('/')))
    ax.axhspan(90, 110, xmin=0, xmax=1, color='0.85', zorder=0, label='about 100 N at 15 mm (goal 90-110 N)')
    ax.axvline(6.0, color='0.5', ls=':', label='paper: linear to about 6 mm')
    ax.set_xlabel('head displacement [mm]')
    ax.set_ylabel('load [N]')
    ax.set_xlim(0, 16)
    ax.set_ylim(0, None)
    ax.legend(fontsize=8, loc='upper left', bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(a.figure, dpi=120)
    return 0


if __name__ == '__main__':
    sys.exit(main())
