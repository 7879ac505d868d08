"""Grains as two-sphere clumps (inputs/in.triaxial_walls -var shape clump; fix multisphere/damping/local):
- every clump template written by inputs/tools/psd_to_templates.py --clump has its class sphere's volume: the
  tool's lens formula against LIGGGHTS' own Monte Carlo mass of the template (an independent computation);
- a small clump specimen between walls (300 clumps of aspect 1.5, to 2 %), on 1 and 2 ranks:
  - the solid volume the input counts from the radii (the lens once, psd_vfactor) equals LIGGGHTS' from the
    grains' masses;
  - static equilibrium after the preparation: each fixed wall carries what the servo wall opposite pushes;
  - the lateral walls hold 50 kPa while the top wall moves; the specimen is strong (stress ratio > 2) and
    contracts first.
(The whole-specimen stress from the contacts is not compared for clumps: the contact virial over the spheres
leaves out the stress carried inside each rigid clump.)
usage: python3 -m pytest check_triaxial_walls_clumps.py   (environment: DSPILE_LMP, DSPILE_MPIEXEC)
"""
import math
import os
import re
import subprocess

import pytest

from dspile_checks import (INPUTS, LMP, MPIEXEC, dense_strength_and_contraction, need, read_csv, run_lmp,
                          walls_confinement_deviation)

ASPECTS = ('1.3', '1.5')
CLASSES = (0, 8, 16)  # the smallest, a middle and the largest size class
N = 300
EPS_END = 0.02
P_CONF_KPA = 50.0
NUMBER = r'[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?'


def sphere_radius(k):
    """radius of class k in the sphere templates of the same sieve curve and scale"""
    for line in open(os.path.join(INPUTS, 'data', 'toyoura_psd_x12.templates')):
        if line.startswith(f'fix pts_psd{k} '):
            return float(line.split('radius constant')[1].split()[0])
    raise LookupError(f'class {k} not in toyoura_psd_x12.templates')


def inserted_mass(tmp_path, aspect, k):
    """LIGGGHTS' mass of one clump of class k (its INFO line after inserting it)"""
    script = f"""units si
atom_style granular
atom_modify map array sort 0 0.0
boundary f f f
newton off
communicate single vel yes
region box block -0.02 0.02 -0.02 0.02 -0.02 0.02 units box
create_box 1 box
include {INPUTS}/data/clumps/toyoura_psd_x12_clump{aspect}.templates
fix one all particledistribution/discrete 32452843 1 pts_psd{k} 1.0
neighbor 0.001 bin
region ins block -0.005 0.005 -0.005 0.005 -0.005 0.005 units box
fix ins all insert/pack seed 49979687 distributiontemplate one insert_every once overlapcheck yes all_in yes particles_in_region 1 region ins
fix ms all multisphere/damping/local 0.5
run 1
"""
    path = tmp_path / f'in.clump{aspect}_{k}'
    path.write_text(script)
    r = subprocess.run(MPIEXEC + ['-np', '1', need(LMP, 'DSPILE_LMP'), '-in', str(path), '-log', 'none'],
                       capture_output=True, text=True, errors='replace', cwd=tmp_path)
    assert r.returncode == 0, r.stdout[-2000:]
    m = re.search(r'inserted 1 particle templates \(mass (' + NUMBER + r')\)', r.stdout)
    assert m, 'no insertion line in:\n' + r.stdout[-2000:]
    return float(m.group(1))


@pytest.mark.parametrize('aspect', ASPECTS)
def test_clump_templates_have_their_class_volume(tmp_path, aspect):
    density = 2650.0  # kg/m3, the templates' (Toyoura sand, data/README.md)
    for k in CLASSES:
        R = sphere_radius(k)
        expected = density * 4.0 / 3.0 * math.pi * R ** 3
        got = inserted_mass(tmp_path, aspect, k)
        print(f'aspect {aspect}, class {k}: LIGGGHTS mass {got:.6e} kg, sphere of radius {R:.4e} m: {expected:.6e} kg')
        # Monte Carlo with 1e6 points: about 1e-3 relative; leaving the lens in would be 10-16 % too heavy
        assert abs(got / expected - 1.0) < 5e-3, f'aspect {aspect}, class {k}: {got} kg against {expected} kg'


@pytest.fixture(scope='module', params=[1, 2], ids=['np1', 'np2'])
def run(request, tmp_path_factory):
    """(screen output, rows of triaxial.csv) of one run on 1 or 2 ranks"""
    need(LMP, 'DSPILE_LMP')
    out = str(tmp_path_factory.mktemp(f'clumps_np{request.param}'))
    text = run_lmp('in.triaxial_walls', out, ranks=request.param, shape='clump', clump_aspect='1.5', N=N,
                   eps_end=EPS_END, n_out=40, n_vtk=1)
    grid = re.search(r'(\d+) by (\d+) by (\d+) MPI processor grid', text)
    assert grid and math.prod(int(g) for g in grid.groups()) == request.param, \
        f'not run on {request.param} ranks ({grid.group(0) if grid else "no processor grid line"})'
    return text, read_csv(out + '/triaxial.csv')


def numbers_of(text, marker):
    line = next(l for l in text.splitlines() if marker in l)
    print(line)
    return [float(x) for x in re.findall(NUMBER, line.split(marker, 1)[1])]


def test_solid_volume_counts_each_lens_once(run):
    text, _ = run
    from_radii, _, from_masses, _ = numbers_of(text, 'solid volume from the radii')[:4]  # each followed by "m3"
    assert abs(from_radii / from_masses - 1.0) < 5e-3, \
        f'solid volume {from_radii} m3 from the radii against {from_masses} m3 from the masses'


def test_fixed_walls_carry_what_the_servo_walls_push(run):
    text, _ = run
    nums = numbers_of(text, 'after confinement: fixed walls')
    fixed, servo = nums[0:3], nums[3:6]
    assert all(abs(s - P_CONF_KPA) < 0.01 * P_CONF_KPA for s in servo), f'servo walls not at p_conf: {servo}'
    assert all(abs(f - s) < 0.02 * s for f, s in zip(fixed, servo)), \
        f'fixed walls {fixed} kPa against the servo walls {servo} kPa (x y z): not in equilibrium'


def test_lateral_walls_hold_the_confinement(run):
    _, rows = run
    dev = walls_confinement_deviation(rows, P_CONF_KPA)
    assert dev < 0.05, f'lateral wall stress off 50 kPa by {100 * dev:.1f} %'


def test_dense_clump_strength_and_contraction(run):
    _, rows = run
    peak, first = dense_strength_and_contraction(rows)
    assert peak > 2.0 and first['eps_v_pct'] > 0.0, \
        f'peak stress ratio {peak:.3f} (need > 2), eps_v {first["eps_v_pct"]:.3f} % at {first["eps_a_pct"]:.2f} % (need contraction)'
