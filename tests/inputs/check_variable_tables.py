"""The inputs' variable tables (inputs/checks/*.vars, doc/check_variables.md) against the inputs and against
bad values.

1. The tables and the inputs agree (no lmp needed):
   - every `variable NAME index` line of in.hload, in.triaxial, in.density, in.triaxial_walls and of the files they include has a row
     in the input's table, and every row names a file (column where) that declares that variable;
   - the input runs `check_variables checks/INPUT.vars folder inputs` right after its variable block;
   - every row has at least one case in bad_variables.table, and every case names a row (or is a variable the
     table lacks on purpose: a name typed wrong).
2. Every case of bad_variables.table stops lmp before anything is made (no box, no run) with
   "ERROR: INPUT: variable NAME = VALUE; allowed: TEXT". By default all cases of one input go into one run (the
   command reports every bad value); with --each every case is a run of its own.

usage: python3 -m pytest check_variable_tables.py [--each] [--np2] [--script in.hload=PATH ...]
  (--np2: also one run on 2 MPI ranks, under DSPILE_MPIEXEC)
  (--script: run that file instead of inputs/in.hload, e.g. a copy with a change not yet in the tree)
Environment: DSPILE_LMP (lmp), DSPILE_SOURCE_DIR (the checkout).
"""
import glob
import os
import re
import subprocess
import time

import pytest

from dspile_checks import INPUTS, LMP, SRC, option

LMP = LMP or os.path.join(SRC, 'build', 'lmp')
TABLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'bad_variables.table')
NAMES = ['in.hload', 'in.triaxial', 'in.density', 'in.triaxial_walls']
TIMEOUT = float(os.environ.get('DSPILE_ERROR_TIMEOUT', '30'))
INDEX_RE = re.compile(r'^\s*variable\s+(\S+)\s+index\b')


def read_vars_table(name):
    """rows of inputs/checks/NAME.vars: name -> (type, allowed, where, line)"""
    rows = {}
    path = os.path.join(INPUTS, 'checks', name + '.vars')
    for n, line in enumerate(open(path), 1):
        w = line.split('#', 1)[0].split()
        if w:
            rows[w[0]] = (w[1], w[2], w[3], n)
    return rows


def included_files(path, seen):
    """the file and every file it includes (include ${inputs}/...; other ${...} in the path: any value; files
    the run writes itself, in its output folder, are not part of the inputs)"""
    if path in seen or not os.path.isfile(path):
        return
    seen.append(path)
    for line in open(path):
        m = re.match(r'^\s*include\s+(\S+)', line)
        if not m:
            continue
        if not m.group(1).startswith('${inputs}'):
            continue   # a file the run writes itself (in ${out}: couple.in, a checkpoint's .vars)
        p = m.group(1).replace('${inputs}', INPUTS)
        for f in sorted(glob.glob(re.sub(r'\$\{[^}]*\}', '*', p))):
            included_files(f, seen)


def index_variables(path):
    return [(m.group(1), n) for n, line in enumerate(open(path), 1) for m in [INDEX_RE.match(line)] if m]


def read_cases():
    cases = []
    for n, line in enumerate(open(TABLE), 1):
        if not line.strip() or line.lstrip().startswith('#'):
            continue
        w = line.split(None, 3)
        if len(w) < 4:
            raise pytest.UsageError(f'{TABLE} line {n}: a case is: input variable value allowed')
        cases.append((w[0], w[1], w[2], w[3].strip(), n))
    return cases


def scripts_given(config):
    """--script INPUT=PATH: the files run instead of inputs/INPUT"""
    scripts = {}
    for spec in option(config, 'script') or []:
        k, _, v = spec.partition('=')
        scripts[k] = os.path.abspath(v)
    return scripts


@pytest.fixture(scope='module')
def cases():
    return read_cases()


@pytest.fixture
def scripts(request):
    return scripts_given(request.config)


def script_of(scripts, name):
    return scripts.get(name, os.path.join(INPUTS, name))


def check_line(name):
    return f'check_variables checks/{name}.vars folder inputs'


def calls_check_variables(script, name):
    """whether the input runs check_variables"""
    return any(l.split('#', 1)[0].strip() == check_line(name) for l in open(script).read().splitlines())


@pytest.mark.parametrize('name', NAMES)
def test_every_index_variable_has_a_row(name, scripts):
    rows = read_vars_table(name)
    script = script_of(scripts, name)
    files = []
    included_files(script, files)
    declared = {}
    for f in files:
        for v, n in index_variables(f):
            declared.setdefault(v, f'{os.path.relpath(f, INPUTS) if f != script else name} line {n}')
    missing = sorted(v for v in declared if v not in rows)
    assert not missing, (f'{name}: index variables of the input and its includes ({len(declared)}) without a row: ' +
                         ', '.join(f'{v} ({declared[v]})' for v in missing))


@pytest.mark.parametrize('name', NAMES)
def test_every_row_names_the_file_that_declares_it(name, scripts):
    script = script_of(scripts, name)
    wrong = []
    for v, (typ, allowed, where, n) in read_vars_table(name).items():
        f = script if where == name else os.path.join(INPUTS, where)
        if not os.path.isfile(f) or v not in [x for x, _ in index_variables(f)]:
            wrong.append(f'{v} (line {n}: {where})')
    assert not wrong, f'{name}: rows that do not name the file that declares them: ' + ', '.join(wrong)


@pytest.mark.parametrize('name', NAMES)
def test_check_variables_right_after_the_variable_block(name, scripts):
    script = script_of(scripts, name)
    lines = open(script).read().splitlines()
    want = check_line(name)
    at = [i for i, l in enumerate(lines) if l.split('#', 1)[0].strip() == want]
    assert at, f'{name}: no line "{want}" in {script}'
    assert len(at) == 1, f'{name}: "{want}" {len(at)} times in {script}'
    before = [l for l in lines[:at[0]] if l.split('#', 1)[0].strip()]
    after = [l for l in lines[at[0] + 1:] if INDEX_RE.match(l)]
    stray = [l for l in before if not INDEX_RE.match(l)] + after
    assert not stray, f'{name}: commands before "{want}" or index variables after it: ' + '; '.join(stray[:3])


@pytest.mark.parametrize('name', NAMES)
def test_every_row_has_a_bad_value_case(name, cases):
    rows = read_vars_table(name)
    have = {v for (i, v, _, _, _) in cases if i == name}
    uncovered = sorted(set(rows) - have)
    assert not uncovered, f'{name}: rows ({len(rows)}) without a bad-value case: ' + ', '.join(uncovered)


@pytest.mark.parametrize('name', NAMES)
def test_every_case_names_a_row(name, cases):
    rows = read_vars_table(name)
    stray = [f'{v} (line {n})' for (i, v, _, allowed, n) in cases
             if i == name and v not in rows and not allowed.startswith('only the variables of')]
    assert not stray, f'{name}: cases that name no row: ' + ', '.join(stray)


def run_lmp(script, pairs, workdir, ranks=0):
    """lmp on `script` with -var NAME VALUE for each pair (inputs and out default to the test's); ranks > 0: under
    DSPILE_MPIEXEC with that many ranks"""
    names = [n for n, _ in pairs]
    out = os.path.join(workdir, 'out')
    os.makedirs(out, exist_ok=True)
    argv = [LMP, '-in', script, '-log', 'none']
    if ranks:
        argv = os.environ.get('DSPILE_MPIEXEC', 'mpirun --oversubscribe').split() + ['-np', str(ranks)] + argv
    if 'inputs' not in names:
        argv += ['-var', 'inputs', INPUTS]
    if 'out' not in names:
        argv += ['-var', 'out', out]
    for n, v in pairs:
        argv += ['-var', n, v]
    cwd = os.path.join(workdir, 'cwd')
    os.makedirs(cwd, exist_ok=True)
    t0 = time.time()
    try:
        r = subprocess.run(argv, cwd=cwd, capture_output=True, text=True, errors='replace', timeout=TIMEOUT)
        rc, text = r.returncode, r.stdout + r.stderr
    except subprocess.TimeoutExpired as e:
        rc, text = None, (e.stdout or b'').decode(errors='replace') if isinstance(e.stdout, bytes) else (e.stdout or '')
    written = os.listdir(cwd) + os.listdir(out)
    return rc, text, time.time() - t0, written


def expected(name, var, value, allowed):
    return f'{name}: variable {var} = {value}; allowed: {allowed}'


@pytest.fixture(scope='module')
def checks_only(tmp_path_factory):
    """a folder with only checks/*.vars (the cases {checks_only}: inputs=a folder without the input files)"""
    d = tmp_path_factory.mktemp('checks_only')
    os.makedirs(d / 'checks')
    for f in glob.glob(os.path.join(INPUTS, 'checks', '*.vars')):
        with open(f) as src, open(d / 'checks' / os.path.basename(f), 'w') as dst:
            dst.write(src.read())
    return str(d)


def planned_runs(config):
    """The lmp runs of the bad values: (label, input, [(variable, value, allowed)] with {inputs}/{checks_only}
    still in them, ranks). By default the bad values of one input go into one run; with --each every case is a run
    of its own; --np2 adds the in.triaxial run on 2 ranks."""
    each, np2 = option(config, 'each'), option(config, 'np2')
    runs = []
    for name in NAMES:
        mine = [(v, val, a) for (i, v, val, a, _) in read_cases() if i == name]
        if each:
            runs += [(f'{name} -var {c[0]} {c[1]}', name, [c], 0) for c in mine]
        else:
            # the folder itself decides where the table is: those cases on their own, the rest in one run
            runs += [(f'{name} -var {c[0]} {c[1]}', name, [c], 0) for c in mine if c[0] == 'inputs']
            rest = [c for c in mine if c[0] != 'inputs']
            runs.append((f'{name} with all {len(rest)} other bad values at once', name, rest, 0))
            if np2 and name == 'in.triaxial':
                runs.append((f'{name} on 2 ranks with all {len(rest)} other bad values', name, rest, 2))
    return runs


def pytest_generate_tests(metafunc):
    if 'bad_run' in metafunc.fixturenames:
        runs = planned_runs(metafunc.config)
        metafunc.parametrize('bad_run', runs, ids=[r[0] for r in runs])


def test_bad_values_stop_before_anything_is_made(bad_run, scripts, checks_only, tmp_path):
    label, name, group, ranks = bad_run
    script = script_of(scripts, name)
    # an input without the check_variables line would run on: its bad values are not run
    assert calls_check_variables(script, name), f'{name}: bad values not run: the input does not call check_variables'

    def subst(s):
        return s.replace('{inputs}', INPUTS).replace('{checks_only}', checks_only)

    group = [(v, subst(val), expected(name, v, subst(val), subst(a))) for v, val, a in group]
    rc, text, secs, written = run_lmp(script, [(v, val) for v, val, _ in group], str(tmp_path), ranks)
    errs = [l for l in text.splitlines() if 'ERROR' in l]
    missing = [fr for _, _, fr in group if not any(fr in l for l in errs)]
    made = [w for w in ('Created orthogonal box', 'Setting up run') if w in text]
    assert rc not in (0, None) and not missing and not made and not written, \
        (f'{label}: exit {rc} after {secs:.1f} s; missing: {missing[:3]}; started: {made}; wrote: {written}\n' +
         '\n'.join(errs[-5:] or text.splitlines()[-8:]))
    print(f'{label}: stops before anything is made ({secs:.1f} s' + (f': {errs[0].strip()})' if len(group) == 1 else ')'))
