#!/usr/bin/env python3
"""Figures of the horizontal loading test like the paper's Figures 7, 8 and 9.

usage: plot_hload.py OUT_DIR
  reads OUT_DIR/load_displacement.csv, OUT_DIR/centre_stress.csv and the particle snapshots
  OUT_DIR/particles_<step>.vtp (first and last) and, if there, OUT_DIR/plates_alone.csv
  (scripts/plates_alone.py), writes OUT_DIR/hload_load.png (Figure 7),
  OUT_DIR/hload_displacement.png (Figure 8), OUT_DIR/hload_centre_stress.png (Figure 9) and prints the
  load at 6 mm and at the end.
"""
import argparse
import csv
import glob
import os
import re
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(l for l in f if not l.startswith('#'))]


def interp(xs, ys, x):
    for (x0, y0), (x1, y1) in zip(zip(xs, ys), zip(xs[1:], ys[1:])):
        if x0 <= x <= x1 and x1 > x0:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    return float('nan')


def read_vtp(path):
    """Particle ids and positions from a LIGGGHTS dump custom/vtk .vtp, read by VTK's own reader (python3-vtk9)."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    ids = grid.GetPointData().GetArray('id')
    if grid.GetNumberOfPoints() == 0 or ids is None:
        sys.exit(f'{path}: no particles or no id array')
    pts = vtk_to_numpy(grid.GetPoints().GetData()).ravel().tolist()
    return {int(i): pts[3 * k:3 * k + 3] for k, i in enumerate(vtk_to_numpy(ids))}


def figure_load(out, rows):
    d = [r['head_disp_mm'] for r in rows]
    load = [r['load_N'] for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(d, load, 'b-', label='dspile DEM + shell FE: head load')
    alone = os.path.join(out, 'plates_alone.csv')  # scripts/plates_alone.py: the plates without the sand
    if os.path.exists(alone):
        a = read_csv(alone)
        ax.plot([r['head_disp_mm'] for r in a], [r['plates_alone_N'] for r in a], 'g--',
                label='the two plates alone (shellfe, no sand)')
    # what the paper reports of the experiment (Sugimoto et al. 2022) and of its DEM (section 4.2)
    # (only these two facts are reported; no load value at 6 mm is, so none is drawn)
    ax.axvline(6.0, color='gray', ls=':', lw=0.8)
    ax.plot([15], [100], 'k*', ms=12, label='paper: about 100 N at 15 mm')
    ax.text(6.1, 5, 'paper: linear up to about 6 mm', fontsize=8, color='gray')
    ax.set_xlabel('head displacement [mm]')
    ax.set_ylabel('horizontal load [N]')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, 'hload_load.png'), dpi=130)


def figure_centre(out, rows):
    d = [r['head_disp_mm'] for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for key, lab, c in (('sigma_xx_kPa', '$\\sigma_{xx}$', 'r'), ('sigma_yy_kPa', '$\\sigma_{yy}$', 'g'),
                        ('sigma_zz_kPa', '$\\sigma_{zz}$', 'b')):
        ax.plot(d, [r[key] for r in rows], c + '-', label=lab)
    ax.axhline(50, color='gray', ls=':', lw=0.8)
    ax.set_xlabel('head displacement [mm]')
    ax.set_ylabel('stress at the centre measurement sphere [kPa]')
    ax.set_title('paper Figure 9: z flat to ~5 mm then rises; x and y fall (active state)', fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, 'hload_centre_stress.png'), dpi=130)


def figure_displacement(out):
    files = glob.glob(os.path.join(out, 'particles_*.vtp'))
    steps = sorted((int(re.search(r'particles_(\d+)\.vtp$', f).group(1)), f) for f in files
                   if re.search(r'particles_(\d+)\.vtp$', f))
    if len(steps) < 2:
        return None
    a, b = read_vtp(steps[0][1]), read_vtp(steps[-1][1])
    common = [i for i in a if i in b]
    x = [a[i][0] * 1e3 for i in common]
    z = [a[i][2] * 1e3 for i in common]
    ux = [(b[i][0] - a[i][0]) * 1e3 for i in common]
    uz = [(b[i][2] - a[i][2]) * 1e3 for i in common]
    fig, ax = plt.subplots(figsize=(5, 8))
    q = ax.quiver(x, z, ux, uz, uz, cmap='coolwarm', angles='xy', scale_units='xy', scale=1.0, width=0.004)
    fig.colorbar(q, ax=ax, label='vertical displacement [mm]')
    ax.set_aspect('equal')
    ax.set_xlabel('x [mm]')
    ax.set_ylabel('z [mm]')
    ax.set_title('particle displacement over the loading (true scale)', fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, 'hload_displacement.png'), dpi=130)
    left = [w for xx, w in zip(x, uz) if xx < min(x) + 0.2 * (max(x) - min(x))]
    right = [w for xx, w in zip(x, uz) if xx > max(x) - 0.2 * (max(x) - min(x))]
    return sum(left) / max(len(left), 1), sum(right) / max(len(right), 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('out_dir')
    out = ap.parse_args().out_dir
    rows = read_csv(os.path.join(out, 'load_displacement.csv'))
    figure_load(out, rows)
    centre = os.path.join(out, 'centre_stress.csv')
    if os.path.exists(centre):
        figure_centre(out, read_csv(centre))
    sides = figure_displacement(out)
    d = [r['head_disp_mm'] for r in rows]
    load = [r['load_N'] for r in rows]
    print(f'load at 6 mm: {interp(d, load, 6.0):.2f} N; at the end ({d[-1]:.2f} mm): {load[-1]:.2f} N')
    alone = os.path.join(out, 'plates_alone.csv')
    if os.path.exists(alone):
        a = read_csv(alone)
        ad, al = [r['head_disp_mm'] for r in a], [r['plates_alone_N'] for r in a]
        print(f'the plates alone: {interp(ad, al, 6.0):.2f} N at 6 mm, {al[-1]:.2f} N at {ad[-1]:.2f} mm '
              f'({al[-1] / load[-1]:.1%} of the load at the end)')
    if sides:
        print(f'mean vertical displacement of the particles next to the left plate {sides[0]:+.3f} mm, '
              f'next to the right plate {sides[1]:+.3f} mm')
    print(f'figures: {out}/hload_load.png hload_displacement.png hload_centre_stress.png')


if __name__ == '__main__':
    main()
