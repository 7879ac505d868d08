"""Shared pieces of the scripted regression tests (tests/*/run_*.py).

The programs under test come from the environment CTest gives every test (tests/support/DspileTesting.cmake):
DSPILE_LMP, DSPILE_SHELLFE, DSPILE_SOURCE_DIR, DSPILE_MPIEXEC. `check` prints one ok/FAIL line per assertion and
records the failures; `exit_code()` is the script's exit status. `run` runs a command with a guard time, so that
a hanging run fails the test instead of stalling CTest. `vtk_array` reads a point array of a .vtu/.vtp output with VTK's
own reader (python3-vtk9).

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
    from dspile_checks import LMP, MPIEXEC, check, exit_code, run
"""
import os
import shlex
import subprocess
import time

LMP = os.environ.get('DSPILE_LMP')
SHELLFE = os.environ.get('DSPILE_SHELLFE')
SRC = os.environ.get('DSPILE_SOURCE_DIR')
MPIEXEC = shlex.split(os.environ.get('DSPILE_MPIEXEC', 'mpirun --oversubscribe'))

failures = []


def check(name, cond, detail=''):
    print(('ok   ' if cond else 'FAIL ') + name + ('' if cond else ': ' + detail))
    if not cond:
        failures.append(name)


def exit_code():
    return 1 if failures else 0


def run(cmd, cwd, guard, env=None):
    """Runs cmd in cwd; returns (exit code, or None if it ran longer than guard seconds; stdout + stderr; seconds)."""
    t0 = time.time()
    try:
        r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, errors='replace', timeout=guard, env=env)
        return r.returncode, r.stdout + r.stderr, time.time() - t0
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode(errors='replace') if isinstance(e.stdout, bytes) else (e.stdout or '')
        return None, out + '\n(timeout after %.0f s)' % guard, time.time() - t0


def read_vtk(path):
    """The data set of a VTK XML file, read by VTK's own reader (python3-vtk9, installed by
    scripts/install-deps.sh): .vtp as poly data, anything else as an unstructured grid. Without the vtk module
    this raises ImportError, so a test that reads VTK output fails instead of passing unread."""
    import vtk
    reader = vtk.vtkXMLPolyDataReader() if path.endswith('.vtp') else vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    if grid is None or grid.GetNumberOfPoints() == 0:
        raise ValueError(f'{path}: VTK read no points')
    return grid


def vtk_array(path, name):
    """Array `name` of a VTK XML file ('Points' for the point coordinates; point data first, then cell data), as
    a flat tuple of floats (x0, y0, z0, x1, ... for vectors)."""
    from vtk.util.numpy_support import vtk_to_numpy
    grid = read_vtk(path)
    if name == 'Points':
        data = grid.GetPoints().GetData()
    else:
        data = grid.GetPointData().GetArray(name)
        if data is None:
            data = grid.GetCellData().GetArray(name)
    if data is None:
        raise KeyError(f'{path}: no array {name!r}')
    return tuple(float(v) for v in vtk_to_numpy(data).ravel())
