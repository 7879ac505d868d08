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

usage: python3 -m pytest run_hload_effects.py [--particles N (800)] [--d-end m (0.002)]   (lmp, shellfe, mpiexec,
       sources from DSPILE_*)
"""
import os
import re
import sys

import pytest

from dspile_checks import bad_input_runs, SHELLFE, SRC, option, run_hload, csv_columns, read_csv, run as run_guarded, \
    vtk_array

C_FRAME = 0.03      # mm/N
S_HEAD = 5.0        # rad/(N m)
GUARD = 600.0


@pytest.fixture(scope='module')
def hload(request, tmp_path_factory):
    """hload(tag, *extra): an in.hload run of this test's size into a folder of its own: (folder, exit code, text)"""
    n = option(request.config, 'particles') or '800'
    d_end = option(request.config, 'd_end') or '0.002'
    top = str(tmp_path_factory.mktemp('hload_effects'))
    return lambda tag, *extra: run_hload(tag, top, n, d_end, *extra, guard=GUARD)


def last_vtu(out):
    files = sorted(f for f in os.listdir(out) if re.fullmatch(r'plates_\d+\.vtu', f))
    return os.path.join(out, files[-1])


@pytest.fixture(scope='module')
def frame_head(hload):
    """the run with eff_frame and eff_head_rot: folder, its shellfe input"""
    out, rc, text = hload('frame_head', '-var', 'eff_frame', repr(C_FRAME), '-var', 'eff_head_rot', repr(S_HEAD))
    assert rc == 0, f'run with eff_frame and eff_head_rot did not end cleanly (exit {rc}):\n' + text[-3000:]
    return out, open(os.path.join(out, 'plates.in')).read()


@pytest.fixture(scope='module')
def heads(frame_head):
    """the last plate snapshot: actuator travel [m], load [N], the head nodes' ux and ry, plate length, and the
    points and rotations"""
    out = frame_head[0]
    last = read_csv(os.path.join(out, 'load_displacement.csv'))[-1]
    d_act = last['head_disp_mm'] * 1e-3     # actuator travel [m]
    F = last['load_N']
    P = vtk_array(last_vtu(out), 'Points')
    U = vtk_array(last_vtu(out), 'displacement')
    R = vtk_array(last_vtu(out), 'rotation')
    n = len(P) // 3
    zmax = max(P[3 * i + 2] for i in range(n))
    nodes = [i for i in range(n) if abs(P[3 * i + 2] - zmax) <= 1e-6]
    ux = [U[3 * i] for i in nodes]
    ry = [R[3 * i + 1] for i in nodes]
    length = zmax - min(P[3 * i + 2] for i in range(n))
    lag = C_FRAME * 1e-3 * F
    print(f'actuator {d_act * 1e3:.4f} mm, load {F:.4f} N, heads at {min(ux) * 1e3:.6f}..{max(ux) * 1e3:.6f} mm,'
          f' actuator - c F = {(d_act - lag) * 1e3:.6f} mm')
    print(f'head rotation about Y {min(ry):.5f}..{max(ry):.5f} rad (d/L = {d_act / length:.5f})')
    return dict(d_act=d_act, F=F, nodes=nodes, ux=ux, ry=ry, length=length, P=P, R=R, n=n)


def test_frame_spring_in_shellfe_input(frame_head):
    k_frame = re.findall(r'^spring plate_left\.u1 ux (\S+) rigid$', frame_head[1], flags=re.M)
    assert len(k_frame) == 1 and abs(float(k_frame[0]) - 1.0 / (C_FRAME * 1e-3)) <= 1e-9 * float(k_frame[0]), \
        f'frame spring 1/c not in the shellfe input: {k_frame}'


def test_head_rotational_springs_no_rigid_clamp(frame_head):
    plates_in = frame_head[1]
    k_rot = re.findall(r'^spring plate_(?:left|right)\.u1 ry (\S+) rigid$', plates_in, flags=re.M)
    assert len(k_rot) == 2 and all(abs(float(k) - 1.0 / S_HEAD) <= 1e-12 for k in k_rot) and \
        not re.search(r'^fix plate_\w+\.u1 ry ', plates_in, flags=re.M), \
        f'head rotational springs 1/s on both heads, no rigid ry clamp: {k_rot}'


def test_load_positive(heads):
    assert heads['F'] > 0, f'load {heads["F"]} N'


def test_both_heads_move_as_one_in_x(heads):
    ux = heads['ux']
    assert len(heads['nodes']) >= 2 and max(ux) - min(ux) <= 1e-9 * heads['d_act'], f'head nodes ux {ux}'


def test_head_lags_actuator_by_c_f(heads):
    # F is printed with 17 digits and read back; the head lag is c F to the Newton tolerance
    lag = C_FRAME * 1e-3 * heads['F']
    ux0, d_act = heads['ux'][0], heads['d_act']
    assert abs(ux0 - (d_act - lag)) <= 1e-4 * lag, f'head at {ux0} m, actuator - c F = {d_act - lag} m'


@pytest.mark.parametrize('side', ['left', 'right'])
def test_head_turns_as_one_about_y(heads, side):
    P, R, n = heads['P'], heads['R'], heads['n']
    xmid = sum(P[3 * i] for i in range(n)) / n
    group = [R[3 * i + 1] for i in heads['nodes'] if (P[3 * i] < xmid if side == 'left' else P[3 * i] > xmid)]
    assert len(group) >= 2 and max(group) - min(group) <= 1e-9 * max(abs(g) for g in group), \
        f'{side} head nodes ry {group}'


def test_heads_turn_more_than_a_tenth_of_d_over_l(heads):
    ry = heads['ry']
    assert min(abs(r) for r in ry) > 0.1 * heads['d_act'] / heads['length'], \
        f'head nodes ry {ry}, 0.1 d/L = {0.1 * heads["d_act"] / heads["length"]}'


def test_plates_alone_with_frame_spring(frame_head, heads):
    # the plates-alone curve of scripts/plates_alone.py (main job) works with a frame spring: it drops the spring,
    # prescribes the head and puts its points at the actuator's travel u + F / K
    out = frame_head[0]
    py = os.environ.get('DSPILE_PYTHON', sys.executable)
    rc2, text2, _ = run_guarded([py, os.path.join(SRC, 'scripts', 'plates_alone.py'), out, SHELLFE, '5'], out, GUARD)
    assert rc2 == 0, 'plates_alone.py failed on a run with a frame spring:\n' + text2[-1500:]
    _, pa = csv_columns(os.path.join(out, 'plates_alone.csv'))
    travel, force = pa[-1][0] * 1e-3, pa[-1][1]   # the first two columns: head travel [mm], load [N]
    d_act = heads['d_act']
    assert abs(travel - (d_act + C_FRAME * 1e-3 * force)) <= 1e-5 * travel, \
        f'plates alone: last point at {travel} m, head + F / K = {d_act + C_FRAME * 1e-3 * force} m (6 digits written)'


BAD = {'negative_frame': (['-var', 'eff_frame', '-0.01'], ['ERROR', 'eff_frame', 'eff_frame >= 0']),
       'frame_rigid_plates': (['-var', 'eff_frame', '0.01', '-var', 'plates', 'rigid'],
                              ['ERROR', 'eff_frame', 'plates shell'])}


@pytest.fixture(scope='module')
def bad_runs(hload):
    return bad_input_runs(hload, BAD)


@pytest.mark.parametrize('tag', list(BAD))
def test_bad_input_stops_with_an_error(bad_runs, tag):
    rc, log, err = bad_runs(tag)
    assert rc not in (0, None), f'{tag}: exit {rc}'


@pytest.mark.parametrize('tag', list(BAD))
def test_bad_input_error_names_variable_and_allowed(bad_runs, tag):
    rc, log, err = bad_runs(tag)
    words = BAD[tag][1]
    assert any(all(w in l for w in words) for l in err), \
        f'{tag}: no ERROR with {words}:\n' + ('\n'.join(err[-3:]) or log[-1500:])


def test_negative_frame_stops_before_the_preparation(bad_runs):
    # the range checks run first; the plates kind is known after preparation
    rc, log, err = bad_runs('negative_frame')
    assert 'Setting up run' not in log, 'negative_frame: did not stop before the preparation:\n' + log[-800:]
