#!/usr/bin/env python3
"""Bit-identical runs (reproducibility, and lmp = the stock LIGGGHTS binary):
1. `lmp` and the stock `/usr/bin/liggghts` (the peer code) give identical thermo output and final particle
   states on a stock input that uses only built-in styles;
2. the same dspile input, seed and rank count run twice give bit-identical output files (CSV and packing),
   on 1 and on 2 ranks.
usage: check_identical_runs.py STOCK_LIGGGHTS
"""
import filecmp
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
from dspile_checks import LMP, MPIEXEC, SRC, arguments, check, exit_code, need  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def run(cmd, cwd):
    os.makedirs(cwd, exist_ok=True)
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, errors='replace')
    if r.returncode != 0:
        print(r.stdout[-2000:], r.stderr[-2000:])
        raise RuntimeError(f'failed: {" ".join(cmd)}')
    return r.stdout


def thermo_lines(text):
    lines, on = [], False
    for l in text.splitlines():
        if l.strip().startswith('Step'):
            on = True
            continue
        if l.startswith('Loop time'):
            on = False
        if on and l.strip():
            lines.append(l.split())
    return lines


def main():
    stock = arguments(__doc__, ('stock', {'help': 'the stock LIGGGHTS executable (/usr/bin/liggghts)'})).stock
    need(LMP, 'DSPILE_LMP')
    inp = os.path.join(HERE, 'in.stock_pour')
    a = thermo_lines(run([stock, '-in', inp, '-log', 'none'], 'stock'))
    b = thermo_lines(run([LMP, '-in', inp, '-log', 'none'], 'lmp'))
    check('lmp and stock liggghts: identical thermo output', a == b and len(a) > 5,
          f'{len(a)} rows; last stock {a[-1] if a else None}, lmp {b[-1] if b else None}', show=True)
    same = filecmp.cmp('stock/final.dump', 'lmp/final.dump', shallow=False)
    check('lmp and stock liggghts: identical final particle states', same, 'final.dump', show=True)
    for ranks in (1, 2):
        outs = []
        for k in range(2):
            out = os.path.abspath(f'tx_np{ranks}_run{k}')
            run(MPIEXEC + ['-np', str(ranks), LMP, '-in', os.path.join(SRC, 'inputs', 'in.triaxial'),
                           '-var', 'inputs', os.path.join(SRC, 'inputs'), '-var', 'out', out, '-var', 'N', '200',
                           '-var', 'eps_end', '0.01', '-var', 'n_vtk', '1', '-log', 'none'], out)
            outs.append(out)
        for f in ('triaxial.csv', 'packing.data'):
            same = filecmp.cmp(os.path.join(outs[0], f), os.path.join(outs[1], f), shallow=False)
            check(f'{ranks} rank(s): same input and seed twice give a bit-identical {f}', same, f, show=True)
    return exit_code()


if __name__ == '__main__':
    sys.exit(main())
