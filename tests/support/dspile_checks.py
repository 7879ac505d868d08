"""The one helper module of the Python regression tests (tests/*/*.py, pytest test modules run by CTest).

tests/conftest.py loads it into pytest: its `pytest_addoption` defines the options CTest passes to a test module
(the programs that are not in the environment, a test's sizes), and `option` reads one of them in a test.
The programs under test come from the environment CTest gives every test (tests/support/DspileTesting.cmake):
DSPILE_LMP, DSPILE_SHELLFE, DSPILE_SOURCE_DIR, DSPILE_DATA_DIR, DSPILE_MPIEXEC.
- A check is a test function with plain `assert`s whose message carries the numbers compared; a table of cases
  is a parametrized test; runs that several checks read are module-scoped fixtures.
- `run` runs a command with a guard time, so that a hanging run fails the test instead of stalling CTest;
  `run_lmp` runs an input of inputs/ through lmp.
- `thermo_lines` reads the thermo tables of a LIGGGHTS screen output or log.
- `read_csv` reads a CSV output (csv.DictReader; '#' comment lines skipped) as rows of floats.
- `vtk_array` / `read_vtk` read .vtu/.vtp outputs with VTK's own reader (python3-vtk9).

    from dspile_checks import LMP, MPIEXEC, run      # tests/conftest.py puts tests/support on sys.path
"""
import csv
import os
import shlex
import signal
import subprocess
import time

import psutil
import pytest

SRC = os.environ.get('DSPILE_SOURCE_DIR', os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                                         '..', '..')))
LMP = os.environ.get('DSPILE_LMP')
SHELLFE = os.environ.get('DSPILE_SHELLFE')
DATA = os.environ.get('DSPILE_DATA_DIR', os.path.join(SRC, 'data'))
INPUTS = os.path.join(SRC, 'inputs')
MPIEXEC = shlex.split(os.environ.get('DSPILE_MPIEXEC', 'mpirun --oversubscribe'))

# The test modules' options (python3 -m pytest FILE --NAME VALUE): name -> (add_argument keywords). One table, as
# pytest reads every option before it knows which module runs.
OPTIONS = {
    # programs CTest builds that are not in DSPILE_* (tests/*/CMakeLists.txt passes them)
    '--closure': dict(default='', help='the dspile-closure executable'),
    '--mock': dict(default='', help='the mock structure executable (dspile-mock-structure)'),
    '--stock': dict(default='', help='the stock LIGGGHTS executable (/usr/bin/liggghts)'),
    # tests/support/expect_error.py: the bad-input table and the command run on each case
    '--table': dict(default='', help='expect_error.py: the table of bad-input cases'),
    '--command': dict(default='', help='expect_error.py: the command line run on each case, {input} for its file'),
    # tests/inputs/check_variable_tables.py
    '--each': dict(action='store_true', help='check_variable_tables.py: every bad-value case a run of its own'),
    '--np2': dict(action='store_true', help='check_variable_tables.py: also one run on 2 MPI ranks'),
    '--script': dict(action='append', default=[], metavar='INPUT=PATH',
                     help='check_variable_tables.py: run PATH instead of inputs/INPUT'),
    # the coupled horizontal loading tests (tests/coupling/run_hload_*.py): the size of their runs (each module has
    # its defaults)
    '--particles': dict(default=None, help='run_hload_*.py: particles of the specimen'),
    '--d-end': dict(default=None, help='run_hload_*.py: head displacement at the end [m]'),
    '--dem-ranks': dict(default=None, help='run_hload_shell.py: DEM ranks'),
    '--more-ranks': dict(default='', metavar='R[,R]',
                         help='run_hload_ranks.py: also seed A on these DEM rank counts (bench/hload_ranks.sh: 4,8)'),
    '--ckpt-every': dict(default=None,
                         help='run_hload_resume.py, run_hload_signal.py: steps between checkpoints'),
    '--prep-method': dict(default='expand', choices=['expand', 'walls'],
                          help='run_hload_resume_prep.py: the preparation stopped and resumed (in.hload prep_method)'),
    '--psd': dict(default=None, help='run_hload_specimen.py: the size distribution'),
    '--analyse': dict(default=None, metavar='OUT',
                      help='run_hload_specimen.py: only check the folder OUT of an earlier run (dump_contacts 1)'),
    '--gravity': dict(default=None, help='run_hload_specimen.py: the gravity [m/s2] of that run (default 9.81)'),
    # tests/fuzz/fuzz_programs.py (defaults: DSPILE_FUZZ_CASES or per target, DSPILE_FUZZ_SEED or 1)
    '--fuzz-only': dict(default='', metavar='TARGET[,TARGET]', help='fuzz_programs.py: only these targets'),
    '--fuzz-cases': dict(type=int, default=None, help='fuzz_programs.py: cases per target'),
    '--fuzz-seed': dict(type=int, default=None, help='fuzz_programs.py: the run seed'),
    '--fuzz-case': dict(type=int, default=-1, help='fuzz_programs.py: only this case number'),
    '--fuzz-guard': dict(type=float, default=60.0, help='fuzz_programs.py: seconds a case may run'),
}


def pytest_addoption(parser):
    group = parser.getgroup('dspile', 'dspile test modules (tests/support/dspile_checks.py)')
    for name, kw in OPTIONS.items():
        group.addoption(name, **kw)


def option(config, name, what=None):
    """Option `name` of this pytest run (its name without the leading dashes, '-' written '_': 'd_end' for
    --d-end); with `what`, a missing value fails the test with a message saying which option it needs."""
    value = config.getoption(name)
    if what and not value:
        pytest.fail(f'--{name.replace("_", "-")} is not given: {what} (ctest passes it; tests/*/CMakeLists.txt)',
                    pytrace=False)
    return value


def need(value, what):
    """Stops with a clear message when a program the test needs is not given (run outside CTest)."""
    if not value:
        pytest.fail(f'{what} is not set (run this test through ctest, or set it)', pytrace=False)
    return value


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


def run_lmp(script, out, ranks=1, **variables):
    """Runs inputs/<script> into folder `out` with -var NAME VALUE for each keyword; raises on failure."""
    os.makedirs(out, exist_ok=True)
    cmd = MPIEXEC + ['-np', str(ranks), need(LMP, 'DSPILE_LMP'), '-in', os.path.join(INPUTS, script),
                     '-var', 'inputs', INPUTS, '-var', 'out', out, '-log', os.path.join(out, 'log.liggghts')]
    for k, v in variables.items():
        cmd += ['-var', k, str(v)]
    r = subprocess.run(cmd, capture_output=True, text=True, errors='replace')
    if r.returncode != 0:
        print(r.stdout[-3000:], r.stderr[-3000:])
        raise RuntimeError(f'{script} failed (exit {r.returncode}): {" ".join(cmd)}')
    return r.stdout


def walls_confinement_deviation(rows, p_conf_kpa):
    """largest relative deviation of in.triaxial_walls' lateral walls from the confinement, after the first tenth
    of the shearing (the servo walls take a few rows to follow the top wall)"""
    return max(abs(r[k] / p_conf_kpa - 1.0) for r in rows[len(rows) // 10:] for k in ('wall_xx_kPa', 'wall_yy_kPa'))


def dense_strength_and_contraction(rows):
    """(peak stress ratio, the row an eighth into the shearing) of a triaxial.csv: a dense frictional packing peaks
    above 2 and contracts before it dilates"""
    return max(r['stress_ratio'] for r in rows), rows[len(rows) // 8]


# The start of the small coupled test inputs (run_coupled_cases, run_restart_cases in tests/coupling): SI units,
# granular atoms, fixed boundaries, and the domain cut along x only between the DEM ranks.
SMALL_INPUT_HEAD = """units si
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
processors * 1 1
"""

# The contact model of the small coupled test inputs (run_coupled_cases, run_restart_cases,
# run_shellfe_partner_cases in tests/coupling): Hookean springs kn = kt = 100 N/m, damping 2000 / 400 kg/s,
# friction 0.5, between the two atom types (1 grains, 2 walls); soft, so that a few thousand steps of 2e-5 s settle
# the grains.
SMALL_CONTACT_MODEL = """neighbor 0.0005 bin
neigh_modify delay 0
fix kn all property/global kn peratomtypepair 2 100 100 100 100
fix kt all property/global kt peratomtypepair 2 100 100 100 100
fix gn all property/global gamman peratomtypepair 2 2000 2000 2000 2000
fix gt all property/global gammat peratomtypepair 2 400 400 400 400
fix mu all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5
pair_style gran model hooke/stiffness tangential history
pair_coeff * *
"""


def thermo_lines(text, rows_only=True):
    """The lines of the thermo tables in a LIGGGHTS screen output or log (after each 'Step ...' header, up to its
    'Loop time' line), stripped: the rows (first field a step number); with rows_only False every non-empty line
    printed inside a table (a warning too), for comparing two outputs line by line."""
    lines, on = [], False
    for line in text.splitlines():
        if line.strip().startswith('Step '):
            on = True
            continue
        if line.startswith('Loop time'):
            on = False
        if on and line.split() and (not rows_only or line.split()[0].isdigit()):
            lines.append(line.strip())
    return lines


def read_csv(path, fieldnames=None):
    """Rows of a CSV output as dicts of floats (csv.DictReader; lines starting with '#' and empty lines skipped;
    `fieldnames` for a file without a header line)."""
    with open(path, newline='') as f:
        rows = list(csv.DictReader((l for l in f if l.strip() and not l.startswith('#')), fieldnames=fieldnames))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def csv_columns(path):
    """The header of a CSV output and its rows as lists of floats, in file order."""
    rows = read_csv(path)
    with open(path, newline='') as f:
        header = next(csv.reader(l for l in f if l.strip() and not l.startswith('#')))
    return header, [[r[k] for k in header] for r in rows]


# The grains of the fix checkpoint tests (tests/fixes/check_checkpoint_*.py): one type, Hooke springs of fixed
# stiffness without damping (kn 1e4, kt 5e3 N/m), friction 0.3, tangential history, dt 1 us.
HOOKE_GRAINS = """fix m1 all property/global kn peratomtypepair 1 1.0e4
fix m2 all property/global kt peratomtypepair 1 5.0e3
fix m3 all property/global gamman peratomtypepair 1 0.0
fix m4 all property/global gammat peratomtypepair 1 0.0
fix m5 all property/global coefficientFriction peratomtypepair 1 0.3
pair_style gran model hooke/stiffness tangential history
pair_coeff * *
timestep 1e-6
"""


# The set-up of the coupled horizontal loading tests (tests/coupling/run_hload_*.py). What they check (coupling,
# rank count, effects, head arrangements) does not depend on the mesh or the way the specimen is made, so they keep
# the set-up they were built with: 6 x 20 = 120 elements per sheet pile instead of in.hload's 300 (2.5 times less
# FE time per exchange), and the wall compression without self-weight (prep_method walls, gravity 0): a few hundred
# particles fill only part of the 60 x 60 x 160 mm box, so the radius expansion would end in a loose cloud that the
# walls then compress under gravity, several times slower (measured: 800 particles beyond the 600 s guard on a
# loaded machine). coupling_hload_specimen checks in.hload's own specimen. HLOAD_PREP_SETUP is the coarser mesh
# alone, with the main job's own preparation (radius expansion, gravity), whose growth stage is checkpointed too
# (tests/coupling/run_hload_resume_prep.py).
HLOAD_PREP_SETUP = ['-var', 'div_w', '6', '-var', 'div_h', '20']
HLOAD_TEST_SETUP = HLOAD_PREP_SETUP + ['-var', 'prep_method', 'walls', '-var', 'gravity', '0']


def hload_cmd(out, n, d_end, *extra, np=1, setup=HLOAD_TEST_SETUP):
    """The command line of run_hload's in.hload run into the folder out on np DEM ranks (run it with cwd out)."""
    return MPIEXEC + ['-np', str(np), need(LMP, 'DSPILE_LMP'), '-in', os.path.join(INPUTS, 'in.hload'),
                      '-log', 'log.lammps', '-var', 'inputs', INPUTS, '-var', 'out', out,
                      '-var', 'N', str(n), '-var', 'psd', 'toyoura_psd_x36', '-var', 'd_end', str(d_end),
                      '-var', 'n_out', '20', '-var', 'n_vtk', '1', '-var', 'shellfe', need(SHELLFE, 'DSPILE_SHELLFE')
                      ] + setup + list(extra)


def run_hload(tag, top, n, d_end, *extra, guard=600.0, np=1, setup=HLOAD_TEST_SETUP):
    """One in.hload run of the coupling tests on np DEM ranks (default 1; HLOAD_TEST_SETUP, Toyoura x36, 20 output
    rows, one snapshot) into top/tag with the extra -var pairs; returns (output folder, exit code or None, output
    text)."""
    out = os.path.join(top, tag)
    os.makedirs(out)
    rc, text, seconds = run(hload_cmd(out, n, d_end, *extra, np=np, setup=setup), out, guard)
    print(f'     {tag}: {seconds:.1f} s')
    return out, rc, text


def session_processes(sid):
    """the live processes of session sid (Open MPI's mpirun puts the ranks it starts into process groups of their
    own, so a signal to mpirun's group does not reach them, but they stay in its session)"""
    found = []
    for p in psutil.process_iter(['pid', 'status']):
        try:
            if os.getsid(p.info['pid']) == sid and p.info['status'] != psutil.STATUS_ZOMBIE:
                found.append(p.info['pid'])
        except (OSError, psutil.Error):
            continue
    return found


def kill_session(sid):
    """SIGKILL to every process of the session, as a node lost does, and waits until none is left"""
    t0 = time.time()
    while time.time() - t0 < 60:
        pids = session_processes(sid)
        if not pids:
            return
        for pid in pids:
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        time.sleep(0.05)
    raise AssertionError(f'processes of session {sid} still alive after SIGKILL: {session_processes(sid)}')


def run_log(out, text):
    """What a run said: its screen output and, if it wrote one, out/log.lammps; and its lines with ERROR.

    errors='replace': libliggghts 3.8's Error::all, about one time in ten (rand() seeded with time()), adds a
    "Tip of the day" line printed from a std::string it has already freed, so a log can hold any bytes."""
    path = os.path.join(out, 'log.lammps')
    log = text + (open(path, errors='replace').read() if os.path.exists(path) else '')
    return log, [l for l in log.splitlines() if 'ERROR' in l]


def bad_input_runs(hload, table):
    """get(tag): the run of table[tag][0] (extra -var pairs) made by hload(tag, *extra) once, on first use, as
    (exit code, log, ERROR lines): the bad-input cases of the run_hload_*.py modules"""
    done = {}

    def get(tag):
        if tag not in done:
            out, rc, text = hload(tag, *table[tag][0])
            done[tag] = (rc,) + run_log(out, text)
        return done[tag]
    return get


def hload_loads(out):
    """step -> load [N] of an in.hload run's load_displacement.csv"""
    return {int(r['step']): r['load_N'] for r in read_csv(os.path.join(out, 'load_displacement.csv'))}


def hload_steps(out):
    """the steps of load_displacement.csv's rows, in file order (a row lost or repeated shows here)"""
    with open(os.path.join(out, 'load_displacement.csv')) as f:
        return [int(l.split(',')[0]) for l in f if l[:1].isdigit()]


def hload_load_rows(out):
    """(head displacement [mm], load [N]) of an in.hload run's load_displacement.csv, in file order"""
    return [(float(r['head_disp_mm']), float(r['load_N'])) for r in read_csv(os.path.join(out, 'load_displacement.csv'))]


def largest_row_difference(out, reference, last=None):
    """max |load - reference load| [N] over the rows of two in.hload runs matched by their place, which must be the
    same head displacements (not by step: a preparation on another rank count may take another number of
    confinement runs, and its loading then starts at another step); over the last `last` rows only if given"""
    rows, ref = hload_load_rows(out), hload_load_rows(reference)
    assert [h for h, _ in rows] == [h for h, _ in ref], \
        f'{out} has other head displacements than {reference}: {[h for h, _ in rows]}'
    if last is not None:
        rows, ref = (rows[-last:], ref[-last:]) if last > 0 else ([], [])
    return max((abs(a[1] - b[1]) for a, b in zip(rows, ref)), default=0.0)


def largest_load_difference(loads, reference, steps):
    """max over steps of |loads[s] - reference[s]| [N] (step -> load dicts of hload_loads; a step missing from
    loads counts as infinitely far), 0 with no steps: how far a resumed or split run strays from the reference"""
    return max((abs(loads.get(s, float('inf')) - reference[s]) for s in steps), default=0.0)


def hload_checkpoint_size(config):
    """N, d_end [m] and the checkpoint -var pair of the checkpoint tests (--particles, --d-end, --ckpt-every)"""
    n = int(option(config, 'particles', 'the particles of the specimen (--particles N)'))
    d_end = float(option(config, 'd_end', 'the head displacement at the end (--d-end m)'))
    ckpt = int(option(config, 'ckpt_every', 'the steps between checkpoints (--ckpt-every S)'))
    return n, d_end, ['-var', 'ckpt_every', str(ckpt)]
