"""Mutation fuzzing of dspile's programs on their input files (process level; the readers in-process: fuzz_readers).

Targets and seeds (valid or near-valid inputs of the repository):
  shellfe        the shellfe executable: small linear/nonlinear problems, shellfe/examples/*.in (run shortened)
  closure_setup  dspile-closure check-data with a mutated set-up (tests/closure/fake_triaxial.cfg) and the data
  closure_data   dspile-closure check-data with mutated data (data/toyoura_triaxial_49kPa_dense.csv)
  lmp_fixes      lmp on the inputs of tests/fixes/bad_input.table: only the lines of damping/local, servo/periodic,
                 measure/sphere are mutated (LIGGGHTS' own commands are not dspile's to fuzz)
  lmp_contact    lmp on tests/contact/bad_input.table: the rrlinear pair_style and property/global lines
  lmp_couple     mpirun -np 1 lmp on tests/coupling/bad_input.table (the mock structure as the partner): the
                 fix shell/couple lines
Mutations: words deleted, duplicated, swapped, replaced by nan, inf, -0, 1e400, huge integers, empty strings,
non-UTF-8 bytes, very long tokens or a word of another seed; lines deleted, duplicated, swapped; truncation;
random bytes. Each case has its own generator (seed, target, case number): a failure is reproduced by its number.

Oracle (independent of the program's own judgement): exit 0, or a non-zero exit with an ERROR line; never a
signal (segfault, abort), never longer than the guard time (hang). A failing case's input is kept in
fuzz_failure_<target>_<case>.in in the working folder. Every case is a pytest case, named TARGET-NUMBER.

usage: python3 -m pytest fuzz_programs.py [--fuzz-cases N] [--fuzz-seed S] [--fuzz-only TARGET[,TARGET]]
       [--fuzz-case K] [--fuzz-guard SECONDS]
       (defaults: DSPILE_FUZZ_CASES or per target, DSPILE_FUZZ_SEED or 1); the programs come from DSPILE_SHELLFE,
       DSPILE_LMP (CTest's environment, tests/support/DspileTesting.cmake) and --closure PATH, --mock PATH.
"""
import hashlib
import os
import random
import re
import shlex
import subprocess
import tempfile
import time

import pytest

from dspile_checks import option

SRC = os.environ.get('DSPILE_SOURCE_DIR', os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..'))
SPECIAL = ['nan', 'NaN', '-nan', 'inf', '-inf', '-0', '0', '-1', '1e400', '-1e400', '1e308', '1e-320',
           '2147483647', '2147483648', '-2147483649', '9223372036854775808', '99999999999999999999999', '1e10',
           '0x10', '1.', '.', '-', '+', 'e5', '1e', '', '""', '\udcff\udcfe', '\udcc3(', 'a\tb', '#', '=', ',', '${X}']
SEP = re.compile(r'([ \t\r\n,=\[\]:;]+)')


def looks_numeric(w):
    return bool(w) and (w[0].isdigit() or (w[0] in '-+.' and len(w) > 1))


def long_token(r):
    return r.choice(['a', '9', '1.', '-', 'e']) * (1 << r.randint(10, 16))


def mutate_line(line, r, words):
    """One mutation of one line (the words of the seeds as the dictionary)."""
    p = SEP.split(line)
    idx = [i for i, x in enumerate(p) if x and not SEP.fullmatch(x)]
    k = r.randrange(9)
    if not idx or k == 8:  # truncation / random bytes
        cut = r.randrange(len(line) + 1)
        return line[:cut] + (''.join(chr(r.randrange(1, 256)) for _ in range(r.randint(0, 6))) if r.random() < 0.5 else '')
    nums = [i for i in idx if looks_numeric(p[i])]
    i = r.choice(nums) if nums and r.random() < 0.5 else r.choice(idx)
    if k == 0:
        p[i] = ''
    elif k == 1:
        p[i] = p[i] + ' ' + p[i]
    elif k == 2:
        j = r.choice(idx)
        p[i], p[j] = p[j], p[i]
    elif k in (3, 4):
        p[i] = r.choice(SPECIAL)
    elif k == 5:
        p[i] = r.choice(words)
    elif k == 6:
        p[i] = long_token(r)
    else:
        p[i] = ('-' + p[i]) if looks_numeric(p[i]) else p[i] + p[i]
    return ''.join(p)


def mutate(text, r, words, focus=None):
    """1..4 mutations; focus: a regular expression selecting the lines that may be mutated (None: any)."""
    lines = text.splitlines(keepends=True)
    for _ in range(r.randint(1, 4)):
        cand = [i for i, l in enumerate(lines) if focus is None or re.search(focus, l)]
        if not cand:
            break
        i = r.choice(cand)
        k = r.randrange(10)
        if k == 0 and focus is None:
            del lines[i]
        elif k == 1:  # a focused line is repeated in place (elsewhere it would only meet LIGGGHTS' order checks)
            lines.insert(i + 1 if focus else r.randrange(len(lines) + 1), lines[i])
        elif k == 2 and focus is None:
            j = r.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
        else:
            nl = '\n' if lines[i].endswith('\n') else ''
            line = lines[i].rstrip('\n')
            # a focused line keeps its head (fix ID group style): the arguments after it are what is fuzzed
            cut = re.search(focus, line).end() if focus and r.random() < 0.9 else 0
            lines[i] = line[:cut] + mutate_line(line[cut:], r, words) + nl
    out = ''.join(lines)
    if focus is None and r.random() < 0.1:
        out = out[:r.randrange(len(out) + 1)]
    return out


def table_bodies(path):
    bodies, cur = [], []
    for l in open(path):
        if l.strip() == '---':
            bodies.append(''.join(cur))
            cur = []
        elif not l.startswith('# name:') and not l.startswith('# expect:'):
            cur.append(l)
    if cur:
        bodies.append(''.join(cur))
    return bodies


def dictionary(seeds):
    return sorted({w for s in seeds for w in SEP.split(s) if w and not SEP.fullmatch(w) and len(w) < 40})


def run_case(argv, cwd, guard):
    t0 = time.time()
    try:
        p = subprocess.run(argv, cwd=cwd, capture_output=True, timeout=guard)
        out = (p.stdout + p.stderr).decode('utf-8', 'replace')
        return p.returncode, out, time.time() - t0
    except subprocess.TimeoutExpired as e:
        out = ((e.stdout or b'') + (e.stderr or b'')).decode('utf-8', 'replace')
        return None, out, time.time() - t0


def judge(rc, out, guard):
    """'' if the case passes the oracle, else what went wrong."""
    if rc is None:
        return f'no end within {guard:.0f} s (hang)'
    if rc < 0:
        return f'killed by signal {-rc}'
    if rc in (134, 136, 139):  # a shell or mpirun reporting a child's SIGABRT, SIGFPE, SIGSEGV
        return f'exit {rc} (a signal of the program)'
    if re.search(r'Segmentation fault|signal 11|Aborted|terminate called|std::bad_alloc|core dumped', out):
        return 'crash reported in the output'
    if rc != 0 and not any('ERROR' in l for l in out.splitlines()):
        return f'exit {rc} without an ERROR line'
    return ''


def safe(text):
    """No case may write outside its folder: output prefixes and file names with '/' are not tried."""
    return not re.search(r'^\s*(output|write_\w+|dump|log|restart|shell)\b[^\n]*/', text, re.M)


def targets(config):
    """The targets the environment and the options allow: name -> (default cases, seeds, focus, argv builder,
    file name). Made once per pytest run."""
    cached = getattr(config, '_dspile_fuzz_targets', None)
    if cached is not None:
        return cached
    shellfe = os.environ.get('DSPILE_SHELLFE')
    lmp = os.environ.get('DSPILE_LMP')
    closure, mock = option(config, 'closure'), option(config, 'mock')
    mpiexec = shlex.split(os.environ.get('DSPILE_MPIEXEC', 'mpirun --oversubscribe'))
    setup = os.path.join(SRC, 'tests/closure/fake_triaxial.cfg')
    data = os.path.join(SRC, 'data/toyoura_triaxial_49kPa_dense.csv')

    small = ('material E 7e10 nu 0.3 thickness 5e-4 density 2700\n'
             'plate p origin 0 0 0 axis_u 0 1 0 axis_v 0 0 1 size 0.06 0.16 divisions 2 4\n'
             'fix p.v0 clamp\nforce p.v1 total 1 0 0\nelemset low box -1 1 -1 1 0 0.08\npressure low 100\n'
             'spring p.v1 uy 1e4\nanalysis static linear\noutput out every 1\n')
    examples = []
    for f in sorted(os.listdir(os.path.join(SRC, 'shellfe/examples'))):
        t = open(os.path.join(SRC, 'shellfe/examples', f)).read()
        t = re.sub(r'divisions \d+ \d+', 'divisions 2 4', t)       # a few seconds at most
        t = re.sub(r'steps \d+', 'steps 2', t)
        t = re.sub(r'time [0-9.e-]+', 'time 2e-4', t)
        examples.append(t)

    found = {}
    if shellfe:
        found['shellfe'] = (40, [small] + examples, None, lambda f: [shellfe, f], 'case.in')
    if closure:
        found['closure_setup'] = (30, [open(setup).read()], None,
                                  lambda f: [closure, 'check-data', '--setup', f, '--data', data], 'case.cfg')
        found['closure_data'] = (30, [open(data).read()], None,
                                 lambda f: [closure, 'check-data', '--setup', setup, '--data', f], 'case.csv')
    if lmp:
        found['lmp_fixes'] = (40, table_bodies(os.path.join(SRC, 'tests/fixes/bad_input.table')),
                              r'damping/local|servo/periodic|measure/sphere', lambda f: [lmp, '-in', f], 'in.case')
        found['lmp_contact'] = (25, table_bodies(os.path.join(SRC, 'tests/contact/bad_input.table')),
                                r'rrlinear|property/global', lambda f: [lmp, '-in', f], 'in.case')
        if mock:
            found['lmp_couple'] = (20, table_bodies(os.path.join(SRC, 'tests/coupling/bad_input.table')),
                                   r'shell/couple', lambda f: mpiexec + ['-np', '1', lmp, '-in', f, '-var', 'mock', mock],
                                   'in.case')
    if not found:
        raise pytest.UsageError('no program to fuzz (DSPILE_SHELLFE / DSPILE_LMP unset, no --closure)')
    config._dspile_fuzz_targets = found
    return found


def seed_of(config):
    return option(config, 'fuzz_seed') or int(os.environ.get('DSPILE_FUZZ_SEED', '1'))


def pytest_generate_tests(metafunc):
    if 'fuzz_case' not in metafunc.fixturenames:
        return
    config = metafunc.config
    only = set(filter(None, option(config, 'fuzz_only').split(',')))
    cases = option(config, 'fuzz_cases') or int(os.environ.get('DSPILE_FUZZ_CASES', '0')) or None
    one = option(config, 'fuzz_case')
    params = []
    for name, (n_default, *_) in targets(config).items():
        if only and name not in only:
            continue
        params += [(name, i) for i in range(cases or n_default) if one < 0 or i == one]
    metafunc.parametrize('fuzz_case', params, ids=[f'{n}-{i}' for n, i in params])


WORDS = {}   # target -> the words of its seeds (the mutations' dictionary)


def test_program_on_mutated_input(fuzz_case, request):
    config = request.config
    name, i = fuzz_case
    n_default, seeds, focus, argv, fname = targets(config)[name]
    words = WORDS.setdefault(name, dictionary(seeds))
    seed, guard = seed_of(config), option(config, 'fuzz_guard')
    h = hashlib.sha256(f'{seed}:{name}:{i}'.encode()).digest()
    r = random.Random(int.from_bytes(h[:8], 'little'))
    text = mutate(r.choice(seeds), r, words, focus)
    while not safe(text):
        text = mutate(r.choice(seeds), r, words, focus)
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, fname)
        with open(path, 'w', encoding='utf-8', errors='surrogateescape') as f:
            f.write(text)
        rc, out, dt = run_case(argv(path), d, guard)
    why = judge(rc, out, guard)
    if why:
        keep = os.path.join(os.getcwd(), f'fuzz_failure_{name}_{i}.in')
        with open(keep, 'w', encoding='utf-8', errors='surrogateescape') as f:
            f.write(text)
        tail = '\n      '.join(out.splitlines()[-6:])
        pytest.fail(f'{name} case {i} (--fuzz-seed {seed} --fuzz-case {i}): {why}; input in {keep}\n      {tail}',
                    pytrace=False)
    if rc == 0:
        print(f'ran  {name} case {i}')
    else:
        err = next(l for l in out.splitlines() if 'ERROR' in l)
        print(f'ok   {name} case {i}: {err[:160]}')
