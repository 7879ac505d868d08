#!/usr/bin/env python3
"""The paper's head arrangement in the coupled horizontal loading test (inputs/in.hload `-var head particles`,
include/hload_head_particles_*.in): loading particles push the left plate's head, chains of width-keeping
particles between the heads carry the push to the right plate, nothing in the FE holds the heads.

Checked against what the run cannot set for itself:
- the head displacement the input reports (read by gauge springs of negligible stiffness on the head nodes) is the
  mean X displacement of the left head's nodes in the last plate snapshot, read back from shellfe's VTK output;
- the shellfe input holds the heads by nothing but those springs (no prescribed dof, no tie, no rotation clamp);
- the chains keep the width: the right head follows the left one (its mean X displacement within 10 % of it), so
  the push reaches the right plate through the particles alone;
- the load (the contact forces between the left plate and the loading particles) is positive and rises with the
  head displacement;
- the heads are not held in rotation: the left head turns about Y (a guided head keeps ry = 0).
Bad input: `head` out of its values, a head effect or `head_z held` with head particles stop before the
preparation, naming the variable, the value and what is allowed.

usage: run_hload_heads.py [N (800)] [d_end m (0.002)]   (lmp, shellfe, mpiexec, sources from DSPILE_*)
"""
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
from dspile_checks import run_log, arguments, run_hload, check, read_csv, exit_code, vtk_array  # noqa: E402

ARGS = arguments(__doc__, ('n', {'nargs': '?', 'default': '800', 'help': 'particles'}),
                 ('d_end', {'nargs': '?', 'default': '0.002', 'help': 'travel of the loading particles [m]'}))
GUARD = 600.0


def hload(tag, top, *extra):
    return run_hload(tag, top, ARGS.n, ARGS.d_end, *extra, guard=GUARD)


def main():
    top = tempfile.mkdtemp(prefix='hload_heads_')
    out, rc, text = hload('particles', top, '-var', 'head', 'particles')
    check('run with head particles ends cleanly', rc == 0, text[-3000:])
    if rc != 0:
        return exit_code()
    plates_in = open(os.path.join(out, 'plates.in')).read()
    check('shellfe input: no head prescribed, tied or clamped', not re.search(
        r'^(partner head|tie |fix plate_\w+\.u1 )', plates_in, flags=re.M), plates_in)
    gauges = re.findall(r'^spring plate_(?:left|right)\.u1 ux (\S+)$', plates_in, flags=re.M)
    check('shellfe input: a gauge spring on each head', len(gauges) == 2, str(gauges))

    rows = read_csv(os.path.join(out, 'load_displacement.csv'))
    d, F = rows[-1]['head_disp_mm'], rows[-1]['load_N']
    vtus = sorted(f for f in os.listdir(out) if re.fullmatch(r'plates_\d+\.vtu', f))
    path = os.path.join(out, vtus[-1])
    P, U, R = vtk_array(path, 'Points'), vtk_array(path, 'displacement'), vtk_array(path, 'rotation')
    n = len(P) // 3
    zmax = max(P[3 * i + 2] for i in range(n))
    xmid = sum(P[3 * i] for i in range(n)) / n
    left = [i for i in range(n) if abs(P[3 * i + 2] - zmax) <= 1e-6 and P[3 * i] < xmid]
    right = [i for i in range(n) if abs(P[3 * i + 2] - zmax) <= 1e-6 and P[3 * i] > xmid]
    ux_l = 1e3 * sum(U[3 * i] for i in left) / len(left)
    ux_r = 1e3 * sum(U[3 * i] for i in right) / len(right)
    ry_l = sum(R[3 * i + 1] for i in left) / len(left)
    print(f'     load {F:.3f} N at head {d:.5f} mm; plate snapshot: left head {ux_l:.5f} mm, right head {ux_r:.5f} mm,'
          f' left head ry {ry_l:.5f} rad')
    # the gauge springs (0.1 N/m per node) carry 1e-4 of the load: their reading is the FE state to that order;
    # the CSV's value and the snapshot come from the same exchange
    check('head displacement = mean X displacement of the left head nodes (VTK)', abs(d - ux_l) <= 1e-4 * abs(ux_l),
          f'{d} vs {ux_l}')
    check('the right head follows through the chains (within 10 %)', abs(ux_r - ux_l) <= 0.1 * abs(ux_l),
          f'{ux_r} vs {ux_l}')
    check('the left head turns (not clamped in rotation): |ry| > 0.1 d/L', abs(ry_l) > 0.1 * d * 1e-3 / (zmax - min(P[2::3])),
          f'{ry_l}')
    loads = [r['load_N'] for r in rows]
    check('load positive at the end', F > 0, f'{F}')
    half = len(loads) // 2
    check('load rises: mean of the second half above the first', sum(loads[half:]) / (len(loads) - half) >
          sum(loads[:half]) / half, str(loads))

    for tag, extra, words in [
            ('head_unknown', ['-var', 'head', 'ideal'], ['ERROR', 'variable head = ideal', 'guided or particles']),
            ('head_frame', ['-var', 'head', 'particles', '-var', 'eff_frame', '0.01'],
             ['ERROR', 'eff_frame = 0.01', 'allowed: 0 with head particles']),
            ('head_z_held', ['-var', 'head', 'particles', '-var', 'head_z', 'held'],
             ['ERROR', 'variable head_z = held', 'allowed: free with head particles'])]:
        out, rc, text = hload(tag, top, *extra)
        log, err = run_log(out, text)
        check(f'{tag}: stops with an error', rc not in (0, None), f'rc {rc}')
        check(f'{tag}: the message names the variable and what is allowed', err and all(w in err[0] for w in words),
              str(err[:1]))
        check(f'{tag}: stops before the preparation', 'preparation:' not in log, log[-1500:])
    return exit_code()


if __name__ == '__main__':
    sys.exit(main())
