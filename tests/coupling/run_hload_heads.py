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
Bad input: `head` out of its values, a head effect or `head_z held` with head particles, and a rotational head
spring (eff_head_rot) with `head_rot free` stop before the preparation, naming the variable, the value and what is
allowed.

usage: python3 -m pytest run_hload_heads.py [--particles N (800)] [--d-end m (0.002): travel of the loading
       particles]   (lmp, shellfe, mpiexec, sources from DSPILE_*)
"""
import os
import re

import pytest

from dspile_checks import bad_input_runs, option, run_hload, read_csv, vtk_array

GUARD = 600.0


@pytest.fixture(scope='module')
def hload(request, tmp_path_factory):
    """hload(tag, *extra): an in.hload run of this test's size into a folder of its own: (folder, exit code, text)"""
    n = option(request.config, 'particles') or '800'
    d_end = option(request.config, 'd_end') or '0.002'
    top = str(tmp_path_factory.mktemp('hload_heads'))
    return lambda tag, *extra: run_hload(tag, top, n, d_end, *extra, guard=GUARD)


@pytest.fixture(scope='module')
def particles(hload):
    """the run with head particles: folder, its shellfe input"""
    out, rc, text = hload('particles', '-var', 'head', 'particles')
    assert rc == 0, f'run with head particles did not end cleanly (exit {rc}):\n' + text[-3000:]
    return out, open(os.path.join(out, 'plates.in')).read()


@pytest.fixture(scope='module')
def heads(particles):
    """load rows; from the last plate snapshot the mean X displacement of the left and right head [mm], the left
    head's rotation about Y, the plate length"""
    out = particles[0]
    rows = read_csv(os.path.join(out, 'load_displacement.csv'))
    vtus = sorted(f for f in os.listdir(out) if re.fullmatch(r'plates_\d+\.vtu', f))
    path = os.path.join(out, vtus[-1])
    P, U, R = vtk_array(path, 'Points'), vtk_array(path, 'displacement'), vtk_array(path, 'rotation')
    n = len(P) // 3
    zmax = max(P[3 * i + 2] for i in range(n))
    xmid = sum(P[3 * i] for i in range(n)) / n
    left = [i for i in range(n) if abs(P[3 * i + 2] - zmax) <= 1e-6 and P[3 * i] < xmid]
    right = [i for i in range(n) if abs(P[3 * i + 2] - zmax) <= 1e-6 and P[3 * i] > xmid]
    h = dict(rows=rows, d=rows[-1]['head_disp_mm'], F=rows[-1]['load_N'],
             ux_l=1e3 * sum(U[3 * i] for i in left) / len(left), ux_r=1e3 * sum(U[3 * i] for i in right) / len(right),
             ry_l=sum(R[3 * i + 1] for i in left) / len(left), length=zmax - min(P[2::3]))
    print(f"load {h['F']:.3f} N at head {h['d']:.5f} mm; plate snapshot: left head {h['ux_l']:.5f} mm, right head "
          f"{h['ux_r']:.5f} mm, left head ry {h['ry_l']:.5f} rad")
    return h


def test_no_head_prescribed_tied_or_clamped(particles):
    plates_in = particles[1]
    assert not re.search(r'^(partner head|tie |fix plate_\w+\.u1 )', plates_in, flags=re.M), \
        'shellfe input prescribes, ties or clamps a head:\n' + plates_in


def test_gauge_spring_on_each_head(particles):
    gauges = re.findall(r'^spring plate_(?:left|right)\.u1 ux (\S+)$', particles[1], flags=re.M)
    assert len(gauges) == 2, f'shellfe input: gauge springs {gauges}, wanted one on each head'


def test_head_displacement_is_mean_of_left_head_nodes(heads):
    # the gauge springs (0.1 N/m per node) carry 1e-4 of the load: their reading is the FE state to that order;
    # the CSV's value and the snapshot come from the same exchange
    d, ux_l = heads['d'], heads['ux_l']
    assert abs(d - ux_l) <= 1e-4 * abs(ux_l), f'head displacement {d} mm vs mean X of the left head nodes {ux_l} mm (VTK)'


def test_right_head_follows_through_chains(heads):
    ux_r, ux_l = heads['ux_r'], heads['ux_l']
    assert abs(ux_r - ux_l) <= 0.1 * abs(ux_l), f'right head {ux_r} mm vs left {ux_l} mm (within 10 %)'


def test_left_head_turns(heads):
    ry_l = heads['ry_l']
    assert abs(ry_l) > 0.1 * heads['d'] * 1e-3 / heads['length'], \
        f'the left head turns by {ry_l} rad, not more than 0.1 d/L (clamped in rotation?)'


def test_load_positive_at_the_end(heads):
    assert heads['F'] > 0, f'load {heads["F"]} N at the end'


def test_load_rises(heads):
    loads = [r['load_N'] for r in heads['rows']]
    half = len(loads) // 2
    assert sum(loads[half:]) / (len(loads) - half) > sum(loads[:half]) / half, \
        f'mean load of the second half not above the first: {loads}'


BAD = {'head_unknown': (['-var', 'head', 'ideal'], ['ERROR', 'variable head = ideal', 'guided or particles']),
       'head_frame': (['-var', 'head', 'particles', '-var', 'eff_frame', '0.01'],
                      ['ERROR', 'eff_frame = 0.01', 'allowed: 0 with head particles']),
       'head_z_held': (['-var', 'head', 'particles', '-var', 'head_z', 'held'],
                       ['ERROR', 'variable head_z = held', 'allowed: free with head particles']),
       'head_rot_free_spring': (['-var', 'head_rot', 'free', '-var', 'eff_head_rot', '0.01'],
                                ['ERROR', 'variable eff_head_rot = 0.01 with head_rot free', 'allowed: eff_head_rot 0'])}


@pytest.fixture(scope='module')
def bad_runs(hload):
    return bad_input_runs(hload, BAD)


@pytest.mark.parametrize('tag', list(BAD))
def test_bad_input_stops_with_an_error(bad_runs, tag):
    rc, log, err = bad_runs(tag)
    assert rc not in (0, None), f'{tag}: exit {rc}'


@pytest.mark.parametrize('tag', list(BAD))
def test_bad_input_message_names_variable_and_allowed(bad_runs, tag):
    rc, log, err = bad_runs(tag)
    words = BAD[tag][1]
    assert err and all(w in err[0] for w in words), f'{tag}: first ERROR line {err[:1]}, wanted {words}'


@pytest.mark.parametrize('tag', list(BAD))
def test_bad_input_stops_before_the_preparation(bad_runs, tag):
    rc, log, err = bad_runs(tag)
    assert 'preparation:' not in log, f'{tag}: did not stop before the preparation:\n' + log[-1500:]
