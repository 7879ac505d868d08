#!/usr/bin/env python3
"""Run tests of the shellfe executable (DSPILE_SHELLFE, DSPILE_MPIEXEC from CTest).

1. Cantilever plate under uniform pressure p (input file, linear): tip deflection q L^4 / (8 E I), q = p b, within 1 %.
2. The paper's plate pair (two piles, heads tied in X, fixed-guided, head moved 15 mm) on 1 and 2 ranks: same
   head reaction; the .pvd lists one .vtu per written step, each .vtu is VTK XML with the right point/cell
   counts and the displacement/rotation/resultant arrays; the reaction CSV has one row per written step.
"""
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
from dspile_checks import MPIEXEC, SHELLFE, arguments, check, exit_code, need, read_vtk, vtk_array  # noqa: E402


def run(inp, np=1, cwd=None):
    cmd = MPIEXEC + ['-np', str(np), need(SHELLFE, 'DSPILE_SHELLFE'), inp]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, timeout=300)
    if r.returncode != 0:
        print(r.stdout, r.stderr)
        sys.exit(f'shellfe failed on {inp}')
    return r.stdout


def value(out, pattern):
    m = re.search(pattern, out)
    if not m:
        sys.exit(f'pattern {pattern!r} not in output:\n{out}')
    return [float(g) for g in m.groups()]


arguments(__doc__)
with tempfile.TemporaryDirectory() as d:
    # 1. pressure on a cantilever plate (nu = 0: strip = beam)
    E, t, b, L, p = 7e10, 2e-3, 0.05, 0.4, 1000.0
    open(os.path.join(d, 'press.in'), 'w').write(f"""
material E {E} nu 0 thickness {t}
plate s origin 0 0 0 axis_u 1 0 0 axis_v 0 1 0 size {L} {b} divisions 20 2
fix s.u0 clamp
pressure s {p}
analysis static linear
""")
    out = run('press.in', cwd=d)
    uz = value(out, r'max displacement ux \S+ uy \S+ uz (\S+)')[0]
    I = b * t**3 / 12
    ref = -p * b * L**4 / (8 * E * I)  # pressure acts against the normal (+z), so the strip bends to -z
    check(f'pressure cantilever: tip {uz:.6e} vs q L^4/(8EI) = {ref:.6e} ({100*(uz/ref-1):+.3f} %)',
          abs(uz / ref - 1) < 0.01)

    # 2. paper plate pair, heads tied in X
    pair = """
material E 7e10 nu 0.3 thickness 5e-4
plate A origin 0 0 0 axis_u 0 1 0 axis_v 0 0 1 size 0.06 0.16 divisions 4 10
plate B origin 0.06 0 0 axis_u 0 1 0 axis_v 0 0 1 size 0.06 0.16 divisions 4 10
fix A.v0 clamp
fix B.v0 clamp
fix A.v1 ux 0.015 ry 0
fix B.v1 ry 0
tie A.v1 B.v1 ux
analysis static linear steps 3
output {prefix}
"""
    results = {}
    for np in (1, 2):
        prefix = f'pair_np{np}'
        open(os.path.join(d, prefix + '.in'), 'w').write(pair.format(prefix=prefix))
        out = run(prefix + '.in', np=np, cwd=d)
        fa = value(out, r'reaction A\.v1: F = \((\S+),')[0]
        fb = value(out, r'reaction B\.v1: F = \((\S+),')[0]
        results[np] = fa + fb
        pvd = ET.parse(os.path.join(d, prefix + '.pvd')).getroot()
        sets = pvd.findall('./Collection/DataSet')
        check(f'{prefix}: .pvd lists {len(sets)} data sets (initial + 3 steps)', len(sets) == 4)
        for ds in sets:
            f = os.path.join(d, ds.get('file'))
            ok = os.path.exists(f)
            if ok:
                head = open(f, 'rb').read().decode('latin-1')
                ok = ('UnstructuredGrid' in head and 'NumberOfPoints="110"' in head and 'NumberOfCells="80"' in head
                      and all(n in head for n in ('displacement', 'rotation', 'membrane_force', 'bending_moment')))
            check(f'{prefix}: {ds.get("file")} is a VTK unstructured grid with 110 points, 80 quads and the fields',
                  ok)
        rows = open(os.path.join(d, prefix + '_reactions.csv')).read().strip().splitlines()
        check(f'{prefix}: reaction CSV has header + 4 rows', len(rows) == 5 and rows[0].startswith('step,time'))
    # read the last step back with VTK's own reader (python3-vtk9; without it this fails, it is not skipped)
    last = os.path.join(d, 'pair_np2_0003.vtu')
    grid = read_vtk(last)
    ux = vtk_array(last, 'displacement')[0::3]
    check(f'VTK reader reads pair_np2_0003.vtu back: {grid.GetNumberOfPoints()} {grid.GetNumberOfCells()} {max(ux)}'
          ' (points, cells, max ux = 0.015)',
          grid.GetNumberOfPoints() == 110 and grid.GetNumberOfCells() == 80 and abs(max(ux) - 0.015) < 1e-12)
    EI = 7e10 * 5e-4**3 * 0.06 / 12
    beam, plate = 2 * 12 * EI * 0.015 / 0.16**3, 2 * 12 * EI / 0.91 * 0.015 / 0.16**3
    check(f'pair reaction 1 rank {results[1]:.8f} N = 2 ranks {results[2]:.8f} N',
          abs(results[1] - results[2]) < 1e-8 * abs(results[1]))
    check(f'pair reaction {results[1]:.4f} N between 2x12EId/L^3 (beam {beam:.4f}, plate {plate:.4f})',
          beam * 0.99 < results[1] < plate * 1.01)

sys.exit(exit_code())
