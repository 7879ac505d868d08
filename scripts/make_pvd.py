#!/usr/bin/env python3
"""Writes a ParaView .pvd collection for a series of VTK files named PREFIX<step>.<ext> (as LIGGGHTS'
`dump custom/vtk` and `dump mesh/vtk` write them), with the simulation time of each file.

usage: make_pvd.py OUT.pvd PREFIX EXT TIMESTEP
  e.g. make_pvd.py out/particles.pvd out/particles_ vtp 2e-6   (time = step * TIMESTEP)
"""
import argparse
import glob
import os
import re


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('pvd', help='the .pvd file to write')
    ap.add_argument('prefix', help='the files PREFIX<step>.EXT')
    ap.add_argument('ext')
    ap.add_argument('timestep', type=float, help='time = step * TIMESTEP')
    a = ap.parse_args()
    pvd, prefix, ext, dt = a.pvd, a.prefix, a.ext, a.timestep
    pat = re.compile(re.escape(os.path.basename(prefix)) + r'(\d+)\.' + re.escape(ext) + '$')
    files = []
    for f in glob.glob(prefix + '*.' + ext):
        m = pat.match(os.path.basename(f))
        if m:
            files.append((int(m.group(1)), f))
    files.sort()
    base = os.path.dirname(os.path.abspath(pvd))
    with open(pvd + '.tmp', 'w') as out:
        out.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n')
        for step, f in files:
            rel = os.path.relpath(os.path.abspath(f), base)
            out.write(f'    <DataSet timestep="{step * dt:.9g}" part="0" file="{rel}"/>\n')
        out.write('  </Collection>\n</VTKFile>\n')
    os.replace(pvd + '.tmp', pvd)  # never leave a half-written collection behind
    print(f'{pvd}: {len(files)} files')


if __name__ == '__main__':
    main()
