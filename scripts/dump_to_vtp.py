#!/usr/bin/env python3
"""Turns the LIGGGHTS text dumps particles_STEP.dump of a run folder (in.hload under an MPMD launch,
inputs/include/hload_dump_mpmd.in) into the VTK PolyData files particles_STEP.vtp that dump custom/vtk writes in a
spawned run: one point per particle, every other column of the dump as a point array (x y z as the points; vx vy vz
and fx fy fz as the 3-vectors v and f). Folders without dumps are left alone. Uses python3-vtk9.

usage: python3 scripts/dump_to_vtp.py FOLDER
"""
import glob
import os
import sys

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

VECTORS = {'v': ('vx', 'vy', 'vz'), 'f': ('fx', 'fy', 'fz')}


def read_dump(path):
    """the columns (name -> array) of the single snapshot in a LIGGGHTS text dump"""
    with open(path) as f:
        lines = f.read().splitlines()
    try:
        n = int(lines[lines.index('ITEM: NUMBER OF ATOMS') + 1])
        head = next(i for i, l in enumerate(lines) if l.startswith('ITEM: ATOMS'))
    except (ValueError, StopIteration, IndexError):
        sys.exit(f'dump_to_vtp.py: {path} is not a LIGGGHTS text dump (no NUMBER OF ATOMS / ATOMS items)')
    names = lines[head].split()[2:]
    rows = lines[head + 1:head + 1 + n]
    if len(rows) != n:
        sys.exit(f'dump_to_vtp.py: {path}: {n} atoms announced, {len(rows)} rows (a dump cut short)')
    data = np.array([r.split() for r in rows], dtype=float).reshape(n, len(names))
    return {name: data[:, j] for j, name in enumerate(names)}


def write_vtp(cols, path):
    n = len(cols['x'])
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.column_stack([cols['x'], cols['y'], cols['z']]), deep=True))
    verts = vtkCellArray()
    for i in range(n):
        verts.InsertNextCell(1)
        verts.InsertCellPoint(i)
    poly = vtkPolyData()
    poly.SetPoints(pts)
    poly.SetVerts(verts)
    used = {'x', 'y', 'z'}
    for name, parts in VECTORS.items():
        if all(p in cols for p in parts):
            arr = numpy_to_vtk(np.column_stack([cols[p] for p in parts]), deep=True)
            arr.SetName(name)
            poly.GetPointData().AddArray(arr)
            used.update(parts)
    for name, values in cols.items():
        if name in used:
            continue
        arr = numpy_to_vtk(values.astype(np.int64) if name in ('id', 'type') else values, deep=True)
        arr.SetName(name)
        poly.GetPointData().AddArray(arr)
    w = vtkXMLPolyDataWriter()
    w.SetFileName(path)
    w.SetInputData(poly)
    if not w.Write():
        sys.exit(f'dump_to_vtp.py: could not write {path}')


def main():
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        sys.exit('usage: dump_to_vtp.py FOLDER (a run folder holding particles_STEP.dump files)')
    dumps = sorted(glob.glob(os.path.join(sys.argv[1], 'particles_*.dump')))
    for d in dumps:
        write_vtp(read_dump(d), d[:-len('.dump')] + '.vtp')
    if dumps:
        print(f'dump_to_vtp.py: {len(dumps)} particle snapshots converted to .vtp in {sys.argv[1]}')


if __name__ == '__main__':
    main()
