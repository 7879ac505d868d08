#!/usr/bin/env python3
"""Figure like the paper's Figure 4: porosity after isotropic compression to 50 kPa against the friction
coefficient used during preparation, one curve per rolling friction coefficient.

usage: plot_density.py DENSITY.csv OUT.png
  DENSITY.csv: rows written by inputs/in.density (columns fric_prep, rfric, porosity, coordination, p_kPa)
"""
import argparse
import csv
from collections import defaultdict

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

# Toyoura sand porosity at the relative densities of the paper (doc/reference.md section 4:
# e = emax - Dr (emax - emin), emax 0.977, emin 0.597-0.605; n = e / (1 + e)).
TOYOURA_N = {'Dr 90 %': 0.388, 'Dr 80 %': 0.402}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('density_csv')
    ap.add_argument('out_png')
    a = ap.parse_args()
    rows = [l for l in open(a.density_csv) if not l.startswith('#') and l.strip()]
    curves = defaultdict(list)
    for r in csv.DictReader(rows):
        curves[float(r['rfric'])].append((float(r['fric_prep']), float(r['porosity'])))
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for rf in sorted(curves):
        pts = sorted(curves[rf])
        ax.plot([p[0] for p in pts], [p[1] for p in pts], 'o-', label=f'rolling friction {rf:g}')
    for name, n in TOYOURA_N.items():
        ax.axhline(n, color='gray', ls='--', lw=0.8)
        ax.text(ax.get_xlim()[0], n, f' Toyoura {name}', va='bottom', fontsize=8, color='gray')
    ax.set_xlabel('friction coefficient during preparation')
    ax.set_ylabel('porosity after 50 kPa isotropic compression')
    ax.set_title('density test (paper Figure 4: about 0.33 at friction 0)', fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out_png, dpi=130)
    print(f'wrote {a.out_png}')


if __name__ == '__main__':
    main()
