#!/usr/bin/env python3
"""rrlinear on 1 and 2 MPI ranks: the same thermo output (kinetic and rotational energy, force on the plate).

Contacts (and their shear and rolling history) cross processor boundaries on 2 ranks; the dynamics before the bed
starts to buckle is not chaotic over these 20000 steps, so both runs must agree to near round-off.
Also checks the run is not trivial: the balls touch the plate and rotate at the end.
usage: check_ranks.py INPUT DATADIR   (environment: DSPILE_LMP, DSPILE_MPIEXEC)
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
from dspile_checks import LMP, MPIEXEC, arguments, check, exit_code, need  # noqa: E402


def thermo(np_, inp, datadir):
    cmd = MPIEXEC + ['-np', str(np_), need(LMP, 'DSPILE_LMP'), '-in', inp, '-var', 'datadir', datadir, '-log', 'none']
    out = subprocess.run(cmd, capture_output=True, check=True).stdout.decode(errors='replace').splitlines()
    rows, on = [], False
    for line in out:
        f = line.split()
        if f and f[0] == 'Step':
            on = True
            continue
        if on and f and f[0].isdigit():
            rows.append([float(x) for x in f])
        elif on and f and f[0] == 'Loop':
            on = False
    return rows


def main():
    a = arguments(__doc__, ('input', {'help': 'the LIGGGHTS input'}),
                  ('datadir', {'help': 'its data folder (-var datadir)'}))
    one, two = thermo(1, a.input, a.datadir), thermo(2, a.input, a.datadir)
    if not check('same number of thermo rows on 1 and 2 ranks, at least 5', len(one) == len(two) and len(one) >= 5,
                 f'thermo rows {len(one)} (1 rank) vs {len(two)} (2 ranks)'):
        return exit_code()
    worst = 0.0
    for a, b in zip(one, two):
        for x, y in zip(a[2:], b[2:]):
            scale = max(abs(x), abs(y), 1e-300)
            worst = max(worst, abs(x - y) / scale if scale > 1e-30 else 0.0)
    last = one[-1]
    print(f'steps {int(last[0])}: ke {last[2]:.6e} J, rotational ke {last[3]:.6e} J, plate fz {last[4]:.6e} N; '
          f'max relative 1-vs-2-rank difference {worst:.2e}')
    check('1 and 2 ranks agree to 1e-7', worst < 1e-7, f'{worst:.2e}')
    check('the balls rotate and press on the plate at the end', last[3] > 0.0 and last[4] < 0.0,
          f'rotational ke {last[3]:.6e}, plate fz {last[4]:.6e}')
    return exit_code()


if __name__ == '__main__':
    sys.exit(main())
