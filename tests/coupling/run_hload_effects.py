#!/usr/bin/env python3
"""The FE-side candidate effects of the closure tool in the coupled horizontal loading test (inputs/in.hload with
shellfe plates; inputs/effects/hload_declare.in, include/hload_plates_shell.in).

frame_compliance (eff_frame = c mm/N): the actuator travels v t; the head, pushed through the frame's spring, must
lag it by exactly the spring's stretch c F, F the load the run reports (statics of a spring in series: no
modelling freedom). Checked on the last plate snapshot: every node of both heads at ux = d - c F (the heads move
as one in X) to 1e-4 of the lag.
head_fixity (eff_head_rot = s rad/(N m)): the shellfe input must hold the heads' rotation about Y by springs of
1/s instead of the rigid clamp, and the heads must then rotate as one about Y, by more than a tenth of d/L (a rigid
clamp keeps ry = 0; s = 5 is about as compliant as the plate itself, EI/L = 0.22 N m/rad, so the head turns by a
good part of a free head's 1.5 d/L).
Bad input: a negative eff_frame (at once, before the preparation) and an FE-side effect with rigid plates (when
the plates are made) stop the run with an ERROR naming the variable and what is allowed.

usage: run_hload_effects.py [N (800)] [d_end m (0.002)]   (lmp, shellfe, mpiexec, sources from DSPILE_*)
"""
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
from dspile_checks import run_log, SHELLFE, SRC, arguments, run_hload, check, csv_columns, read_csv, exit_code, failures, run as run_guarded, vtk_array  # noqa: E402


ARGS = arguments(__doc__, ('n', {'nargs': '?', 'default': '800', 'help': 'particles'}),
                 ('d_end', {'nargs': '?', 'default': '0.002', 'help': 'head displacement [m]'}))
N, D_END = ARGS.n, ARGS.d_end
C_FRAME = 0.03      # mm/N
S_HEAD = 5.0        # rad/(N m)
GUARD = 600.0


def hload(tag, top, *extra):
    return run_hload(tag, top, N, D_END, *extra, guard=GUARD)


def last_vtu(out):
    files = sorted(f for f in os.listdir(out) if re.fullmatch(r'plates_\d+\.vtu', f))
    return os.path.join(out, files[-1])


def main():
    top = tempfile.mkdtemp(prefix='hload_effects_')
    out, rc, text = hload('frame_head', top, '-var', 'eff_frame', repr(C_FRAME), '-var', 'eff_head_rot', repr(S_HEAD))
    check('run with eff_frame and eff_head_rot ends cleanly', rc == 0, text[-3000:])
    if rc != 0:
        return exit_code()
    plates_in = open(os.path.join(out, 'plates.in')).read()
    k_frame = re.findall(r'^spring plate_left\.u1 ux (\S+) rigid$', plates_in, flags=re.M)
    k_rot = re.findall(r'^spring plate_(?:left|right)\.u1 ry (\S+) rigid$', plates_in, flags=re.M)
    check('frame spring 1/c in the shellfe input', len(k_frame) == 1 and
          abs(float(k_frame[0]) - 1.0 / (C_FRAME * 1e-3)) <= 1e-9 * float(k_frame[0]), str(k_frame))
    check('head rotational springs 1/s on both heads, no rigid ry clamp', len(k_rot) == 2 and
          all(abs(float(k) - 1.0 / S_HEAD) <= 1e-12 for k in k_rot) and
          not re.search(r'^fix plate_\w+\.u1 ry ', plates_in, flags=re.M), str(k_rot))

    last = read_csv(os.path.join(out, 'load_displacement.csv'))[-1]
    d_act = last['head_disp_mm'] * 1e-3     # actuator travel [m]
    F = last['load_N']
    P = vtk_array(last_vtu(out), 'Points')
    U = vtk_array(last_vtu(out), 'displacement')
    n = len(P) // 3
    zmax = max(P[3 * i + 2] for i in range(n))
    heads = [i for i in range(n) if abs(P[3 * i + 2] - zmax) <= 1e-6]
    ux = [U[3 * i] for i in heads]
    lag = C_FRAME * 1e-3 * F
    print(f'     actuator {d_act * 1e3:.4f} mm, load {F:.4f} N, heads at {min(ux) * 1e3:.6f}..{max(ux) * 1e3:.6f} mm,'
          f' actuator - c F = {(d_act - lag) * 1e3:.6f} mm')
    check('load positive', F > 0, f'{F}')
    check('both heads move as one in X', len(heads) >= 2 and max(ux) - min(ux) <= 1e-9 * d_act, str(ux))
    # F is printed with 17 digits and read back; the head lag is c F to the Newton tolerance
    check('head lags the actuator by c F', abs(ux[0] - (d_act - lag)) <= 1e-4 * lag, f'{ux[0]} vs {d_act - lag}')
    R = vtk_array(last_vtu(out), 'rotation')
    ry = [R[3 * i + 1] for i in heads]
    length = zmax - min(P[3 * i + 2] for i in range(n))
    print(f'     head rotation about Y {min(ry):.5f}..{max(ry):.5f} rad (d/L = {d_act / length:.5f})')
    xmid = sum(P[3 * i] for i in range(n)) / n
    for side, group in (('left', [R[3 * i + 1] for i in heads if P[3 * i] < xmid]),
                        ('right', [R[3 * i + 1] for i in heads if P[3 * i] > xmid])):
        check(f'{side} head turns as one about Y', len(group) >= 2 and
              max(group) - min(group) <= 1e-9 * max(abs(g) for g in group), str(group))
    check('heads turn by more than 0.1 d/L', min(abs(r) for r in ry) > 0.1 * d_act / length, str(ry))

    # the plates-alone curve of scripts/plates_alone.py (main job) works with a frame spring: it drops the spring,
    # prescribes the head and puts its points at the actuator's travel u + F / K
    py = os.environ.get('DSPILE_PYTHON', sys.executable)
    rc2, text2, _ = run_guarded([py, os.path.join(SRC, 'scripts', 'plates_alone.py'), out, SHELLFE, '5'], out, GUARD)
    check('plates_alone.py runs on a run with a frame spring', rc2 == 0, text2[-1500:])
    if rc2 == 0:
        _, pa = csv_columns(os.path.join(out, 'plates_alone.csv'))
        travel, force = pa[-1][0] * 1e-3, pa[-1][1]   # the first two columns: head travel [mm], load [N]
        check("plates alone: last point at head + F / K (6 digits written)",
              abs(travel - (d_act + C_FRAME * 1e-3 * force)) <= 1e-5 * travel,
              f'{travel} vs {d_act + C_FRAME * 1e-3 * force}')

    for tag, extra, words in [
            ('negative_frame', ['-var', 'eff_frame', '-0.01'], ['ERROR', 'eff_frame', 'eff_frame >= 0']),
            ('frame_rigid_plates', ['-var', 'eff_frame', '0.01', '-var', 'plates', 'rigid'],
             ['ERROR', 'eff_frame', 'plates shell'])]:
        out, rc, text = hload(tag, top, *extra)
        log, err = run_log(out, text)
        check(f'{tag}: stops with an error', rc not in (0, None), f'rc {rc}')
        check(f'{tag}: the error names the variable and what is allowed',
              any(all(w in l for w in words) for l in err), '\n'.join(err[-3:]) or log[-1500:])
        if tag == 'negative_frame':   # the range checks run first; the plates kind is known after preparation
            check(f'{tag}: stops before the preparation', 'Setting up run' not in log, log[-800:])
    print('PASS' if not failures else 'FAILED: ' + '; '.join(failures))
    return exit_code()


if __name__ == '__main__':
    sys.exit(main())
