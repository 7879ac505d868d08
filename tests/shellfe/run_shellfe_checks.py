"""Tests of the shellfe executable (DSPILE_SHELLFE, DSPILE_MPIEXEC from CTest); python3 -m pytest run_shellfe_checks.py.

1. Cantilever plate under uniform pressure p (input file, linear): tip deflection q L^4 / (8 E I), q = p b, within 1 %.
2. The paper's plate pair (two piles, heads tied in X, fixed-guided, head moved 15 mm) on 1 and 2 ranks: same
   head reaction; the .pvd lists one .vtu per written step, each .vtu is VTK XML with the right point/cell
   counts and the displacement/rotation/resultant arrays; the reaction CSV has one row per written step.
"""
import os
import re
import subprocess
import xml.etree.ElementTree as ET

import pytest

from dspile_checks import MPIEXEC, SHELLFE, need, read_vtk, vtk_array

RANKS = (1, 2)

PAIR = """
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


def run(inp, np=1, cwd=None):
    cmd = MPIEXEC + ['-np', str(np), need(SHELLFE, 'DSPILE_SHELLFE'), inp]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, timeout=300)
    assert r.returncode == 0, f'shellfe failed on {inp}:\n{r.stdout}\n{r.stderr}'
    return r.stdout


def value(out, pattern):
    m = re.search(pattern, out)
    assert m, f'pattern {pattern!r} not in output:\n{out}'
    return [float(g) for g in m.groups()]


def test_pressure_cantilever(tmp_path):
    # nu = 0: strip = beam
    E, t, b, L, p = 7e10, 2e-3, 0.05, 0.4, 1000.0
    (tmp_path / 'press.in').write_text(f"""
material E {E} nu 0 thickness {t}
plate s origin 0 0 0 axis_u 1 0 0 axis_v 0 1 0 size {L} {b} divisions 20 2
fix s.u0 clamp
pressure s {p}
analysis static linear
""")
    out = run('press.in', cwd=tmp_path)
    uz = value(out, r'max displacement ux \S+ uy \S+ uz (\S+)')[0]
    I = b * t**3 / 12
    ref = -p * b * L**4 / (8 * E * I)  # pressure acts against the normal (+z), so the strip bends to -z
    assert abs(uz / ref - 1) < 0.01, \
        f'pressure cantilever: tip {uz:.6e} vs q L^4/(8EI) = {ref:.6e} ({100*(uz/ref-1):+.3f} %)'


@pytest.fixture(scope='module')
def pair(tmp_path_factory):
    """The plate pair run on 1 and 2 ranks: folder, and per rank count the summed head reaction."""
    d = tmp_path_factory.mktemp('pair')
    reaction = {}
    for np in RANKS:
        prefix = f'pair_np{np}'
        (d / (prefix + '.in')).write_text(PAIR.format(prefix=prefix))
        out = run(prefix + '.in', np=np, cwd=d)
        fa = value(out, r'reaction A\.v1: F = \((\S+),')[0]
        fb = value(out, r'reaction B\.v1: F = \((\S+),')[0]
        reaction[np] = fa + fb
    return d, reaction


@pytest.mark.parametrize('np', RANKS)
def test_pair_vtk_output(pair, np):
    d, _ = pair
    prefix = f'pair_np{np}'
    sets = ET.parse(os.path.join(d, prefix + '.pvd')).getroot().findall('./Collection/DataSet')
    assert len(sets) == 4, f'{prefix}: .pvd lists {len(sets)} data sets, wanted 4 (initial + 3 steps)'
    for ds in sets:
        f = os.path.join(d, ds.get('file'))
        assert os.path.exists(f), f'{prefix}: {ds.get("file")} listed in the .pvd does not exist'
        head = open(f, 'rb').read().decode('latin-1')
        assert ('UnstructuredGrid' in head and 'NumberOfPoints="110"' in head and 'NumberOfCells="80"' in head
                and all(n in head for n in ('displacement', 'rotation', 'membrane_force', 'bending_moment'))), \
            f'{prefix}: {ds.get("file")} is not a VTK unstructured grid with 110 points, 80 quads and the fields'


@pytest.mark.parametrize('np', RANKS)
def test_pair_reaction_csv(pair, np):
    d, _ = pair
    rows = open(os.path.join(d, f'pair_np{np}_reactions.csv')).read().strip().splitlines()
    assert len(rows) == 5 and rows[0].startswith('step,time'), \
        f'pair_np{np}: reaction CSV has {len(rows)} lines, wanted header + 4 rows; header {rows[:1]}'


def test_vtk_reader_reads_last_step(pair):
    # the last step read back with VTK's own reader (python3-vtk9; without it this fails, it is not skipped)
    d, _ = pair
    last = os.path.join(d, 'pair_np2_0003.vtu')
    grid = read_vtk(last)
    ux = vtk_array(last, 'displacement')[0::3]
    assert grid.GetNumberOfPoints() == 110 and grid.GetNumberOfCells() == 80 and abs(max(ux) - 0.015) < 1e-12, \
        f'pair_np2_0003.vtu: {grid.GetNumberOfPoints()} points, {grid.GetNumberOfCells()} cells, max ux {max(ux)}' \
        ' (wanted 110, 80, 0.015)'


def test_pair_reaction_same_on_2_ranks(pair):
    _, r = pair
    assert abs(r[1] - r[2]) < 1e-8 * abs(r[1]), f'pair reaction 1 rank {r[1]:.8f} N != 2 ranks {r[2]:.8f} N'


def test_pair_reaction_between_beam_and_plate(pair):
    _, r = pair
    EI = 7e10 * 5e-4**3 * 0.06 / 12
    beam, plate = 2 * 12 * EI * 0.015 / 0.16**3, 2 * 12 * EI / 0.91 * 0.015 / 0.16**3
    assert beam * 0.99 < r[1] < plate * 1.01, \
        f'pair reaction {r[1]:.4f} N not between 2x12EId/L^3 (beam {beam:.4f}, plate {plate:.4f})'
