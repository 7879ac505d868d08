"""in.hload's radius expansion makes a W x W x H specimen only if N particles of the size distribution fill that box
to a porosity the preparation can reach (0.34-0.44, the density test's range). An N that does not is refused
after the insertion, before the preparation, naming N, the psd and the N that would fit.

Independent check of the numbers in the message: the particles are placed at random from the same size
distribution, so their mean volume is (nearly) the same for any N, and 1 - porosity must grow in proportion to N;
and the range of N it names must be that proportion taken to the range's two porosities.
"""
import os
import re

import pytest

from dspile_checks import INPUTS, LMP, MPIEXEC, need, run, run_log

PSD = 'toyoura_psd_x36'
CASES = {'too_few': 1500, 'too_many': 2600}   # 2000 fill the box at the test's porosity (coupling_hload_specimen)
GUARD = 300.0   # s; each run stops within seconds, after the insertion
MESSAGE = re.compile(r'ERROR: in\.hload: variable N = (\d+) with psd (\S+) fills the W x W x H box \(.*\) to porosity '
                     r'([0-9.eE+-]+); allowed: porosity 0\.34-0\.44 \(the density test range\), here N from (\d+) to '
                     r'(\d+)')


@pytest.fixture(scope='module')
def runs(tmp_path_factory):
    top = str(tmp_path_factory.mktemp('hload_fill'))
    done = {}
    for tag, n in CASES.items():
        out = os.path.join(top, tag)
        os.makedirs(out)
        cmd = MPIEXEC + ['-np', '1', need(LMP, 'DSPILE_LMP'), '-in', os.path.join(INPUTS, 'in.hload'),
                         '-log', 'log.lammps', '-var', 'inputs', INPUTS, '-var', 'out', out, '-var', 'N', str(n),
                         '-var', 'psd', PSD]
        rc, text, seconds = run(cmd, out, GUARD)
        log, errors = run_log(out, text)
        match = next((MESSAGE.search(l) for l in errors if MESSAGE.search(l)), None)
        done[tag] = (rc, log, errors, match)
    return done


@pytest.mark.parametrize('tag', list(CASES))
def test_refused_with_a_nonzero_exit(runs, tag):
    rc, log, errors, match = runs[tag]
    assert rc not in (0, None), f'{tag}: exit {rc}\n' + log[-1500:]


@pytest.mark.parametrize('tag', list(CASES))
def test_message_names_n_psd_and_allowed(runs, tag):
    rc, log, errors, match = runs[tag]
    assert match, f'{tag}: no fill ERROR line; ERROR lines: {errors[:3]}'
    assert int(match.group(1)) == CASES[tag] and match.group(2) == PSD, match.group(0)


@pytest.mark.parametrize('tag', list(CASES))
def test_stops_before_the_preparation(runs, tag):
    rc, log, errors, match = runs[tag]
    assert 'preparation:' not in log, f'{tag}: did not stop before the preparation:\n' + log[-1500:]


def test_porosity_side_of_the_range(runs):
    few, many = runs['too_few'][3], runs['too_many'][3]
    assert few and many
    assert float(few.group(3)) > 0.44 and float(many.group(3)) < 0.34, (few.group(0), many.group(0))


def test_solid_volume_in_proportion_to_n(runs):
    # 1 - porosity = N v_mean / (W W H): the two runs' solid fractions per particle agree within the sampling
    # scatter of v_mean (a few hundred to a few thousand draws of the size distribution: about 5 %)
    few, many = runs['too_few'][3], runs['too_many'][3]
    per_particle = [(1.0 - float(m.group(3))) / int(m.group(1)) for m in (few, many)]
    assert abs(per_particle[0] / per_particle[1] - 1.0) < 0.05, per_particle


@pytest.mark.parametrize('tag', list(CASES))
def test_range_of_n_is_the_proportion_at_the_two_porosities(runs, tag):
    m = runs[tag][3]
    n, fill, n_min, n_max = int(m.group(1)), float(m.group(3)), int(m.group(4)), int(m.group(5))
    per_particle = (1.0 - fill) / n
    assert abs(n_min * per_particle - (1.0 - 0.44)) <= per_particle, (n_min, 1.0 - 0.44, per_particle)
    assert abs(n_max * per_particle - (1.0 - 0.34)) <= per_particle, (n_max, 1.0 - 0.34, per_particle)
