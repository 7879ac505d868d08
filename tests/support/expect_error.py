#!/usr/bin/env python3
"""Bad-input test driver: runs a program on each case of a table and checks that it stops with a clear error.

A case passes when the program exits non-zero within the time limit, prints a line with "ERROR" that contains
every expected word (the offending command/keyword and, where given, the allowed range), and leaves files that
existed before the run untouched. LIGGGHTS' error->all ends a run with MPI_Finalize + exit(1), so this is done
out of process.

Table format (one case per block, blocks separated by a line '---'):
    # name: short description
    # expect: word1 | word2          (words that must appear in the ERROR line, case-insensitive)
    <input lines>

usage: expect_error.py TABLE -- COMMAND ... {input}     ({input} is replaced by the case's input file)
"""
import argparse
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dspile_checks import arguments, check, exit_code  # noqa: E402


def parse_table(path):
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
            sys.exit(f'{path}: every case needs "# name:" and "# expect:" lines')
        out.append((name, expect, ''.join(body)))
    return out


def main():
    a = arguments(__doc__, ('table', {'help': 'the table of bad-input cases'}),
                  ('command', {'nargs': argparse.REMAINDER, 'help': '-- COMMAND ... with {input} for the case file'}))
    cmd = a.command[1:] if a.command[:1] == ['--'] else a.command
    if not cmd:
        sys.exit(__doc__)
    table = a.table
    timeout = float(os.environ.get('DSPILE_ERROR_TIMEOUT', '60'))
    for name, expect, body in parse_table(table):
        with tempfile.TemporaryDirectory() as d:
            inp = os.path.join(d, 'in.case')
            open(inp, 'w').write(body)
            keep = os.path.join(d, 'written_before.txt')
            open(keep, 'w').write('data written before the run\n')
            argv = [a.replace('{input}', inp) for a in cmd]
            try:
                # errors='replace': libliggghts sometimes prints a garbled second copy of an ERROR line
                r = subprocess.run(argv, cwd=d, capture_output=True, text=True, errors='replace',
                                   timeout=timeout)
                text = r.stdout + r.stderr
                rc = r.returncode
            except subprocess.TimeoutExpired:
                check(name, False, f'no error within {timeout:.0f} s (hang)')
                continue
            err_lines = [l for l in text.splitlines() if 'ERROR' in l]
            ok = rc != 0 and err_lines and all(any(w in l.lower() for l in err_lines) for w in expect)
            ok = ok and open(keep).read() == 'data written before the run\n'
            check(name, ok, err_lines[0].strip() if ok else
                  f'exit {rc}, wanted ERROR with {expect}; got:\n' + '\n'.join(text.splitlines()[-8:]), show=True)
    return exit_code()


if __name__ == '__main__':
    sys.exit(main())
