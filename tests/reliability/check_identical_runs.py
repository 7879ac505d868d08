"""Bit-identical runs (reproducibility, and lmp = the stock LIGGGHTS binary):
1. `lmp` and the stock `/usr/bin/liggghts` (the peer code) give identical thermo output and final particle
   states on a stock input that uses only built-in styles;
2. the same dspile input, seed and rank count run twice give bit-identical output files (CSV and packing),
   on 1 and on 2 ranks.
usage: python3 -m pytest check_identical_runs.py --stock STOCK_LIGGGHTS   (environment: DSPILE_LMP, DSPILE_MPIEXEC)
"""
import filecmp
import os
import subprocess

import pytest

from dspile_checks import LMP, MPIEXEC, SRC, need, option, thermo_lines

HERE = os.path.dirname(os.path.abspath(__file__))


def run(cmd, cwd):
    os.makedirs(cwd, exist_ok=True)
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, errors='replace')
    assert r.returncode == 0, f'failed: {" ".join(cmd)}\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}'
    return r.stdout


def thermo_table(text):
    """every line inside the thermo tables, split: rows and anything else the run printed there"""
    return [l.split() for l in thermo_lines(text, rows_only=False)]


@pytest.fixture(scope='module')
def stock_and_lmp(request, tmp_path_factory):
    """the stock input run by the stock binary and by lmp: folder, thermo rows of each"""
    stock = option(request.config, 'stock', 'the stock LIGGGHTS executable (/usr/bin/liggghts)')
    d = tmp_path_factory.mktemp('stock_vs_lmp')
    inp = os.path.join(HERE, 'in.stock_pour')
    a = thermo_table(run([stock, '-in', inp, '-log', 'none'], str(d / 'stock')))
    b = thermo_table(run([need(LMP, 'DSPILE_LMP'), '-in', inp, '-log', 'none'], str(d / 'lmp')))
    return d, a, b


def test_lmp_and_stock_identical_thermo(stock_and_lmp):
    _, a, b = stock_and_lmp
    assert a == b and len(a) > 5, f'{len(a)} rows; last stock {a[-1] if a else None}, lmp {b[-1] if b else None}'


def test_lmp_and_stock_identical_final_particles(stock_and_lmp):
    d = stock_and_lmp[0]
    assert filecmp.cmp(d / 'stock' / 'final.dump', d / 'lmp' / 'final.dump', shallow=False), \
        'lmp and stock liggghts: final.dump differs'


@pytest.fixture(scope='module', params=[1, 2], ids=['np1', 'np2'])
def twice(request, tmp_path_factory):
    """in.triaxial (200 particles, 1 % strain) run twice on the same rank count: ranks, the two output folders"""
    ranks = request.param
    outs = []
    for k in range(2):
        out = str(tmp_path_factory.mktemp(f'tx_np{ranks}_run{k}'))
        run(MPIEXEC + ['-np', str(ranks), need(LMP, 'DSPILE_LMP'), '-in', os.path.join(SRC, 'inputs', 'in.triaxial'),
                       '-var', 'inputs', os.path.join(SRC, 'inputs'), '-var', 'out', out, '-var', 'N', '200',
                       '-var', 'eps_end', '0.01', '-var', 'n_vtk', '1', '-log', 'none'], out)
        outs.append(out)
    return ranks, outs


@pytest.mark.parametrize('f', ['triaxial.csv', 'packing.data'])
def test_same_input_and_seed_twice_bit_identical(twice, f):
    ranks, outs = twice
    assert filecmp.cmp(os.path.join(outs[0], f), os.path.join(outs[1], f), shallow=False), \
        f'{ranks} rank(s): the same input and seed twice give different {f}'
