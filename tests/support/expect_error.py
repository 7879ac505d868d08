"""Bad-input tests: runs a program on each case of a table and checks that it stops with a clear error.

A case passes when the program exits non-zero within the time limit, prints a line with "ERROR" that contains
every expected word (the offending command/keyword and, where given, the allowed range), and leaves files that
existed before the run untouched. LIGGGHTS' error->all ends a run with MPI_Finalize + exit(1), so this is done
out of process.

Table format (one case per block, blocks separated by a line '---'):
    # name: short description
    # expect: word1 | word2          (words that must appear in the ERROR line, case-insensitive)
    <input lines>

usage: python3 -m pytest tests/support/expect_error.py --table TABLE --command 'COMMAND ... {input}'
       ({input} is replaced by the case's input file; one pytest case per table case, named by its "# name:")
"""
import os
import shlex
import subprocess

import pytest

from dspile_checks import option

TIMEOUT = float(os.environ.get('DSPILE_ERROR_TIMEOUT', '60'))   # [s] a case running longer hangs
BEFORE = 'data written before the run\n'


def parse_table(path):
    """The cases of a table: (name, expected words (lower case), input text)."""
    cases, cur = [], []
    for line in open(path):
        if line.strip() == '---':
            cases.append(cur)
            cur = []
        else:
            cur.append(line)
    if any(l.strip() for l in cur):
        cases.append(cur)
    out = []
    for lines in cases:
        name, expect, body = None, [], []
        for l in lines:
            if l.startswith('# name:'):
                name = l.split(':', 1)[1].strip()
            elif l.startswith('# expect:'):
                expect = [w.strip().lower() for w in l.split(':', 1)[1].split('|') if w.strip()]
            else:
                body.append(l)
        if name is None or not expect:
            raise pytest.UsageError(f'{path}: every case needs "# name:" and "# expect:" lines')
        out.append((name, expect, ''.join(body)))
    return out


def pytest_generate_tests(metafunc):
    if 'case' in metafunc.fixturenames:
        table = option(metafunc.config, 'table')
        if not table:
            raise pytest.UsageError('expect_error.py needs --table TABLE and --command "COMMAND ... {input}"')
        cases = parse_table(table)
        metafunc.parametrize('case', cases, ids=[c[0] for c in cases])


def test_stops_with_clear_error(case, request, tmp_path):
    name, expect, body = case
    cmd = shlex.split(option(request.config, 'command', 'the command run on each case, with {input}'))
    inp = tmp_path / 'in.case'
    inp.write_text(body)
    keep = tmp_path / 'written_before.txt'
    keep.write_text(BEFORE)
    argv = [a.replace('{input}', str(inp)) for a in cmd]
    try:
        # errors='replace': libliggghts sometimes prints a garbled second copy of an ERROR line
        r = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, errors='replace', timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        pytest.fail(f'{name}: no error within {TIMEOUT:.0f} s (hang)', pytrace=False)
    text = r.stdout + r.stderr
    err_lines = [l for l in text.splitlines() if 'ERROR' in l]
    got = f'exit {r.returncode}, wanted ERROR with {expect}; got:\n' + '\n'.join(text.splitlines()[-8:])
    assert r.returncode != 0 and err_lines, got
    assert all(any(w in l.lower() for l in err_lines) for w in expect), got
    assert keep.read_text() == BEFORE, f'{name}: the run changed a file written before it'
    print(err_lines[0].strip())
