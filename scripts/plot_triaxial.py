#!/usr/bin/env python3
"""Figure like the paper's Figure 5: stress ratio and volumetric strain against axial strain, DEM against the
measured Toyoura sand test. Also prints the peak and residual (large-strain) friction angles.

usage: plot_triaxial.py OUT_DIR [MEASURED.csv]
  reads OUT_DIR/triaxial.csv (written by inputs/in.triaxial), writes OUT_DIR/triaxial.png and
  OUT_DIR/triaxial_summary.txt
"""
import argparse
import csv
import math
import os

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    rows = [l for l in open(path) if not l.startswith('#') and l.strip()]
    return list(csv.DictReader(rows))


def col(rows, name):
    return [float(r[name]) if r[name] not in ('', None) else math.nan for r in rows]


def friction_angle(sr):
    """Mobilised friction angle from the principal stress ratio R = s1/s3: sin(phi) = (R-1)/(R+1)."""
    return math.degrees(math.asin((sr - 1.0) / (sr + 1.0)))


def summary(eps, sr):
    i_peak = max(range(len(sr)), key=lambda i: sr[i])
    # residual: mean over the last fifth of the axial strain range (large-strain plateau)
    emax = eps[-1]
    tail = [s for e, s in zip(eps, sr) if e >= 0.8 * emax]
    sr_res = sum(tail) / len(tail)
    return {'peak_sr': sr[i_peak], 'peak_eps_pct': eps[i_peak], 'peak_phi_deg': friction_angle(sr[i_peak]),
            'residual_sr': sr_res, 'residual_phi_deg': friction_angle(sr_res), 'max_eps_pct': emax}


def plot_measured(a1, a2, path):
    """The measured test (columns eps_a_pct, sr, eps_v_pct; empty cells skipped), if `path` is given and exists,
    with its reading uncertainty as error bars: stress ratio on a1, volumetric strain on a2."""
    if not (path and os.path.exists(path)):
        return
    meas = read_csv(path)
    me, msr, mev = col(meas, 'eps_a_pct'), col(meas, 'sr'), col(meas, 'eps_v_pct')
    pts = [(e, r) for e, r in zip(me, msr) if not math.isnan(r)]
    a1.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=0.05, xerr=0.1, fmt='ko', ms=3,
                label='Toyoura, Fukushima & Tatsuoka 1984 (49 kPa)')
    pts = [(e, v) for e, v in zip(me, mev) if not math.isnan(v)]
    a2.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=0.15, xerr=0.1, fmt='ko', ms=3,
                label='Toyoura, Fukushima & Tatsuoka 1984 (49 kPa)')


def finish_axes(fig, a1, a2):
    """The grids and the strain axes' labels of the figure (dilation upwards), then its layout."""
    a1.grid(alpha=0.3)
    a2.set_xlabel('axial strain  [%]')
    a2.set_ylabel('volumetric strain [%]  (dilation < 0)')
    a2.invert_yaxis()
    a2.grid(alpha=0.3)
    fig.tight_layout()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('out_dir')
    ap.add_argument('measured', nargs='?', help='the measured curve (data/toyoura_triaxial_49kPa_dense.csv)')
    a = ap.parse_args()
    out = a.out_dir
    sim = read_csv(os.path.join(out, 'triaxial.csv'))
    eps, sr, ev = col(sim, 'eps_a_pct'), col(sim, 'stress_ratio'), col(sim, 'eps_v_pct')
    s = summary(eps, sr)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.5, 7.5), sharex=True)
    a1.plot(eps, sr, 'b-', label='dspile DEM (rrlinear)')
    a2.plot(eps, ev, 'b-', label='dspile DEM (rrlinear)')
    plot_measured(a1, a2, a.measured)
    a1.axhline(s['peak_sr'], color='b', ls=':', lw=0.8)
    a1.set_ylabel('stress ratio  $\\sigma_1/\\sigma_3$')
    a1.set_title(f"peak {s['peak_phi_deg']:.1f}$^\\circ$ at {s['peak_eps_pct']:.1f} %, "
                 f"large-strain {s['residual_phi_deg']:.1f}$^\\circ$ (paper: 42$^\\circ$ / 27$^\\circ$)", fontsize=10)
    a1.legend(fontsize=8)
    finish_axes(fig, a1, a2)
    fig.savefig(os.path.join(out, 'triaxial.png'), dpi=130)
    with open(os.path.join(out, 'triaxial_summary.txt'), 'w') as f:
        for k, v in s.items():
            f.write(f'{k} {v:.4f}\n')
    for k, v in s.items():
        print(f'{k:18s} {v:8.3f}')


if __name__ == '__main__':
    main()
