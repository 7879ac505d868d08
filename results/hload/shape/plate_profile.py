#!/usr/bin/env python3
"""The plates' X displacement along their height in the last plates_*.vtu of in.hload runs (markdown): the mean over
each row of nodes of the left / the right plate at the base (z = 0), mid-height, the sand's top (z = H) and the
head, and what part of the head's displacement reaches the sand's top.
usage: plate_profile.py [--H 0.16] OUT [OUT ...]"""
import argparse
import glob
import os

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def plate_rows(path):
    """the left and the right plate, each as (z of its rows of nodes, undeformed, m; mean ux of each row, mm)"""
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    x = vtk_to_numpy(g.GetPoints().GetData())
    u = vtk_to_numpy(g.GetPointData().GetArray('displacement'))
    x0 = x - u
    plates = []
    for side in (x0[:, 0] < np.median(x0[:, 0]), x0[:, 0] >= np.median(x0[:, 0])):
        z = np.round(x0[side, 2], 5)
        zs = np.unique(z)
        plates.append((zs, np.array([1e3 * u[side][z == zz, 0].mean() for zz in zs])))
    return plates


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--H', type=float, default=0.16, help='the sand height in m (in.hload: H)')
    ap.add_argument('runs', nargs='+', metavar='OUT')
    a = ap.parse_args()
    print('| run | z = 0 | z = H/2 | z = H (sand top) | head | sand top / head |')
    print('|---|---|---|---|---|---|')
    for out in a.runs:
        last = sorted(glob.glob(os.path.join(out, 'plates_*.vtu')))[-1]
        plates = plate_rows(last)
        pick = lambda k, z: plates[k][1][np.argmin(abs(plates[k][0] - z))]
        head = max(plates[0][0][-1], plates[1][0][-1])
        cells = [(pick(0, z), pick(1, z)) for z in (0.0, 0.5 * a.H, a.H, head)]
        text = ' | '.join(f'{l:.2f} / {r:.2f}' for l, r in cells)
        print(f'| {os.path.basename(out.rstrip("/"))} | {text} | {cells[2][0] / cells[3][0]:.2f} |')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
