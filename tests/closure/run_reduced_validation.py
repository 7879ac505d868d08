"""Reduced validation of the closure tool with the real model (lmp, inputs/in.triaxial), for CI:
a) "measured" data made by the model with one catalog effect (contact stiffness: Emod x 1.4, strength 0.4,
   not told to the tool) on a packing the tool never sees, with noise at the measured data's uncertainty: the
   tool must name the effect, at least halve the weighted error and recover the strength within 3 of its own
   packing-equivalent strengths (the full validation's 25 % is reported; it is not reachable at this run size);
b) the same without any effect (another unseen packing): the tool must add no effect.
The truth is the strength the data were made with; this script checks the tool's JSON reports against it. Small runs: 300 particles to 6 % axial strain, two candidates.

usage: python3 -m pytest run_reduced_validation.py --closure DSPILE_CLOSURE      (environment: DSPILE_LMP,
       DSPILE_SOURCE_DIR, DSPILE_DATA_DIR; DSPILE_CLOSURE_CACHE: a run cache to reuse, default a fresh one)
"""
import json
import os
import subprocess

import pytest

from dspile_checks import DATA as data_dir, LMP, SRC as src, option

TRUTH = 0.4   # the contact stiffness strength the data of undeclared_stiffness are made with


@pytest.fixture(scope='module')
def validate(request, tmp_path_factory):
    """validate(name, args): the tool's validation into a folder of its own; (exit code, report, stderr, folder)"""
    closure = option(request.config, 'closure', 'the dspile-closure executable')
    lmp = LMP or os.path.join(src, 'build', 'lmp')
    out = str(tmp_path_factory.mktemp('closure_reduced'))
    common = ['--setup', os.path.join(src, 'closure', 'setups', 'triaxial.cfg'),
              '--data', os.path.join(data_dir, 'toyoura_triaxial_49kPa_dense.csv'),
              '--cache', os.environ.get('DSPILE_CLOSURE_CACHE', os.path.join(out, 'cache')), '--jobs', '2',
              '--grid', '0.25', '--set', 'lmp=' + lmp, '--set', 'N=300', '--set', 'eps_end=0.06',
              '--set', 'effects=contact_stiffness,shape_rolling']

    def run(name, args):
        d = os.path.join(out, name)
        r = subprocess.run([closure, 'validate'] + common + args + ['--out', d], capture_output=True, text=True)
        rep_path = os.path.join(d, 'closure_report.json')
        assert os.path.exists(rep_path), '%s: no report (exit %d)\n%s' % (name, r.returncode, r.stderr[-2000:])
        print(open(os.path.join(d, 'closure_report.md')).read())
        return r.returncode, json.load(open(rep_path))
    return run


def summary(detail, rep):
    return '%s; verdict %s, chi2 %.4g -> %.4g (noise level %.4g), %d runs, %.0f s' % (
        detail, rep['verdict'], rep['chi2_before'], rep['chi2_after'], rep['noise_limit_chi2'], rep['runs_done'],
        rep['wall_seconds'])


# Checked: the right effect, the weighted error at least halved, and the strength within 3 of the tool's own
# packing-equivalent strengths of the truth (its error bar must be honest). The full validation's 25 % strength
# criterion is printed but not asserted here: at 300 particles the packing scatter alone moves the strength by more
# than that (results/closure/validation.md).
def test_undeclared_stiffness(validate):
    rc, r = validate('undeclared_stiffness', ['--effect', 'contact_stiffness', '--strength', str(TRUTH),
                                              '--seed', '10069', '--noise-seed', '5'])
    cand = [c for c in r['candidates'] if c['name'] == 'contact_stiffness'][0]
    s_pack = cand['strength_packing_equivalent']
    err = abs(r['strength_fitted'] - TRUTH) if r['effect_added'] == 'contact_stiffness' else float('inf')
    detail = summary('named %s at %s (truth contact_stiffness %g): strength error %.3g = %.2f x the tool\'s packing-'
                     'equivalent strength %.3g (required <= 3); the full validation\'s 25 %% criterion: %s' % (
                         r['effect_added'], r['strength_fitted'], TRUTH, err, err / s_pack, s_pack,
                         'met' if err <= 0.25 * TRUTH else 'NOT met at this run size (%.0f %%)' % (100 * err / TRUTH)), r)
    print(detail)
    assert r['effect_added'] == 'contact_stiffness' and r['chi2_after'] <= 0.5 * r['chi2_before'] \
        and err <= 3.0 * s_pack, detail
    assert rc in (0, 2), f'exit {rc}: {detail}'   # 2: one of the tool's own validation checks failed (reported)


def test_control_none(validate):
    rc, r = validate('control_none', ['--effect', 'none', '--seed', '10067', '--noise-seed', '4'])
    detail = summary('added "%s"' % r['effect_added'], r)
    print(detail)
    assert r['effect_added'] == '', detail
    assert rc in (0, 2), f'exit {rc}: {detail}'
