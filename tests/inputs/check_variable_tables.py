#!/usr/bin/env python3
"""The inputs' variable tables (inputs/checks/*.vars, doc/check_variables.md) against the inputs and against
bad values.

1. The tables and the inputs agree (no lmp needed):
   - every `variable NAME index` line of in.hload, in.triaxial, in.density and of the files they include has a row
     in the input's table, and every row names a file (column where) that declares that variable;
   - the input runs `check_variables checks/INPUT.vars folder inputs` right after its variable block;
   - every row has at least one case in bad_variables.table, and every case names a row (or is a variable the
     table lacks on purpose: a name typed wrong).
2. Every case of bad_variables.table stops lmp before anything is made (no box, no run) with
   "ERROR: INPUT: variable NAME = VALUE; allowed: TEXT". By default all cases of one input go into one run (the
   command reports every bad value); with --each every case is a run of its own.

usage: check_variable_tables.py [--each] [--np2] [--script in.hload=PATH ...]
  (--np2: also one run on 2 MPI ranks, under DSPILE_MPIEXEC)
  (--script: run that file instead of inputs/in.hload, e.g. a copy with a change not yet in the tree)
Environment: DSPILE_LMP (lmp), DSPILE_SOURCE_DIR (the checkout).
"""
import glob
import os
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
from dspile_checks import INPUTS, LMP, SRC, arguments, check, exit_code, failures  # noqa: E402

LMP = LMP or os.path.join(SRC, 'build', 'lmp')
TABLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'bad_variables.table')
NAMES = ['in.hload', 'in.triaxial', 'in.density']
TIMEOUT = float(os.environ.get('DSPILE_ERROR_TIMEOUT', '30'))
INDEX_RE = re.compile(r'^\s*variable\s+(\S+)\s+index\b')

unchecked = set()   # inputs without the check_variables line: their bad values are not run (they would run on)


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
            sys.exit(f'{TABLE} line {n}: a case is: input variable value allowed')
        cases.append((w[0], w[1], w[2], w[3].strip(), n))
    return cases


def check_tables(cases, scripts):
    for name in NAMES:
        rows = read_vars_table(name)
        script = scripts.get(name, os.path.join(INPUTS, name))
        files = []
        included_files(script, files)
        declared = {}
        for f in files:
            for v, n in index_variables(f):
                declared.setdefault(v, f'{os.path.relpath(f, INPUTS) if f != script else name} line {n}')
        missing = sorted(v for v in declared if v not in rows)
        check(f'{name}: every index variable of the input and its includes has a row ({len(declared)})',
              not missing, ', '.join(f'{v} ({declared[v]})' for v in missing))
        wrong = []
        for v, (typ, allowed, where, n) in rows.items():
            f = script if where == name else os.path.join(INPUTS, where)
            if not os.path.isfile(f) or v not in [x for x, _ in index_variables(f)]:
                wrong.append(f'{v} (line {n}: {where})')
        check(f'{name}: every row names the file that declares it', not wrong, ', '.join(wrong))

        lines = open(script).read().splitlines()
        want = f'check_variables checks/{name}.vars folder inputs'
        at = [i for i, l in enumerate(lines) if l.split('#', 1)[0].strip() == want]
        ok = len(at) == 1
        detail = f'no line "{want}" in {script}' if not at else ''
        if ok:
            before = [l for l in lines[:at[0]] if l.split('#', 1)[0].strip()]
            after = [l for l in lines[at[0] + 1:] if INDEX_RE.match(l)]
            stray = [l for l in before if not INDEX_RE.match(l)] + after
            ok = not stray
            detail = 'commands before it or index variables after it: ' + '; '.join(stray[:3])
        check(f'{name}: runs "{want}" right after its variable block', ok, detail)
        if not at:
            unchecked.add(name)

        have = {v for (i, v, _, _, _) in cases if i == name}
        uncovered = sorted(set(rows) - have)
        check(f'{name}: every row has a bad-value case ({len(rows)} rows)', not uncovered, ', '.join(uncovered))
        stray = [f'{v} (line {n})' for (i, v, _, allowed, n) in cases
                 if i == name and v not in rows and not allowed.startswith('only the variables of')]
        check(f'{name}: every case names a row', not stray, ', '.join(stray))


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


def run_cases(cases, scripts, each, np2):
    with tempfile.TemporaryDirectory() as tmp:
        checks_only = os.path.join(tmp, 'checks_only')
        os.makedirs(os.path.join(checks_only, 'checks'))
        for f in glob.glob(os.path.join(INPUTS, 'checks', '*.vars')):
            with open(f) as src, open(os.path.join(checks_only, 'checks', os.path.basename(f)), 'w') as dst:
                dst.write(src.read())

        def subst(s):
            return s.replace('{inputs}', INPUTS).replace('{checks_only}', checks_only)

        runs = []   # (label, script, [(var, value, fragment)], ranks)
        for name in NAMES:
            if name in unchecked:
                check(f'{name}: bad values not run: the input does not call check_variables', False)
                continue
            script = scripts.get(name, os.path.join(INPUTS, name))
            mine = [(v, subst(val), expected(name, v, subst(val), subst(a))) for (i, v, val, a, _) in cases
                    if i == name]
            if each:
                runs += [(f'{name} -var {c[0]} {c[1]}', script, [c], 0) for c in mine]
            else:
                # the folder itself decides where the table is: those cases on their own, the rest in one run
                runs += [(f'{name} -var {v} {val}', script, [(v, val, fr)], 0) for (v, val, fr) in mine
                         if v == 'inputs']
                rest = [c for c in mine if c[0] != 'inputs']
                runs.append((f'{name} with all {len(rest)} other bad values at once', script, rest, 0))
                if np2 and name == 'in.triaxial':
                    runs.append((f'{name} on 2 ranks with all {len(rest)} other bad values', script, rest, 2))
        for k, (label, script, group, ranks) in enumerate(runs):
            work = os.path.join(tmp, f'run{k}')
            rc, text, secs, written = run_lmp(script, [(v, val) for v, val, _ in group], work, ranks)
            errs = [l for l in text.splitlines() if 'ERROR' in l]
            missing = [fr for _, _, fr in group if not any(fr in l for l in errs)]
            made = [w for w in ('Created orthogonal box', 'Setting up run') if w in text]
            ok = rc not in (0, None) and not missing and not made and not written
            detail = (f'exit {rc} after {secs:.1f} s; missing: {missing[:3]}; started: {made}; wrote: {written}\n' +
                      '\n'.join(errs[-5:] or text.splitlines()[-8:]))
            check(f'{label}: stops before anything is made' +
                  (f' ({secs:.1f} s: {errs[0].strip()})' if ok and len(group) == 1 else f' ({secs:.1f} s)'),
                  ok, detail)


def main():
    a = arguments(__doc__, ('--each', {'action': 'store_true', 'help': 'every bad-value case a run of its own'}),
                  ('--np2', {'action': 'store_true', 'help': 'also one run on 2 MPI ranks'}),
                  ('--script', {'action': 'append', 'default': [], 'metavar': 'INPUT=PATH',
                                'help': 'run PATH instead of inputs/INPUT'}))
    scripts = {}
    for spec in a.script:
        k, _, v = spec.partition('=')
        scripts[k] = os.path.abspath(v)
    cases = read_cases()
    check_tables(cases, scripts)
    run_cases(cases, scripts, a.each, a.np2)
    if failures:
        print(f'FAILED ({len(failures)}): ' + '; '.join(failures))
    return exit_code()


if __name__ == '__main__':
    sys.exit(main())
