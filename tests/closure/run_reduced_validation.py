#!/usr/bin/env python3
"""Reduced validation of the closure tool with the real model (lmp, inputs/in.triaxial), for CI:
a) "measured" data made by the model with one catalog effect (contact stiffness: Emod x 1.4, strength 0.4,
   not told to the tool) on a packing the tool never sees, with noise at the measured data's uncertainty: the
   tool must name the effect, at least halve the weighted error and recover the strength within 3 of its own
   packing-equivalent strengths (the full validation's 25 % is reported; it is not reachable at this run size);
b) the same without any effect (another unseen packing): the tool must add no effect.
The truth is the strength the data were made with; this script checks the tool's JSON reports against it. Small runs: 300 particles to 6 % axial strain, two candidates.

usage: run_reduced_validation.py DSPILE_CLOSURE      (environment: DSPILE_LMP, DSPILE_SOURCE_DIR, DSPILE_DATA_DIR;
       DSPILE_CLOSURE_CACHE: a run cache to reuse, default a fresh one)
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
from dspile_checks import DATA as data_dir, LMP, SRC as src, arguments, check, exit_code  # noqa: E402

closure = arguments(__doc__, ('closure', {'help': 'the dspile-closure executable'})).closure
lmp = LMP or os.path.join(src, 'build', 'lmp')
out = tempfile.mkdtemp(prefix='closure_reduced_')
common = ['--setup', os.path.join(src, 'closure', 'setups', 'triaxial.cfg'),
          '--data', os.path.join(data_dir, 'toyoura_triaxial_49kPa_dense.csv'),
          '--cache', os.environ.get('DSPILE_CLOSURE_CACHE', os.path.join(out, 'cache')), '--jobs', '2', '--grid', '0.25',
          '--set', 'lmp=' + lmp, '--set', 'N=300', '--set', 'eps_end=0.06',
          '--set', 'effects=contact_stiffness,shape_rolling']


def case(name, args, criterion):
    d = os.path.join(out, name)
    r = subprocess.run([closure, 'validate'] + common + args + ['--out', d], capture_output=True, text=True)
    rep_path = os.path.join(d, 'closure_report.json')
    if not os.path.exists(rep_path):
        check(name, False, 'no report (exit %d)\n%s' % (r.returncode, r.stderr[-2000:]))
        return
    rep = json.load(open(rep_path))
    ok, detail = criterion(rep)
    ok = ok and r.returncode in (0, 2)   # 2: one of the tool's own validation checks failed (reported below)
    check(name, ok, '%s; verdict %s, chi2 %.4g -> %.4g (noise level %.4g), %d runs, %.0f s' % (
        detail, rep['verdict'], rep['chi2_before'], rep['chi2_after'], rep['noise_limit_chi2'], rep['runs_done'],
        rep['wall_seconds']), show=True)
    print(open(os.path.join(d, 'closure_report.md')).read())


truth = 0.4


def stiffness_found(r):
    cand = [c for c in r['candidates'] if c['name'] == 'contact_stiffness'][0]
    s_pack = cand['strength_packing_equivalent']
    err = abs(r['strength_fitted'] - truth) if r['effect_added'] == 'contact_stiffness' else float('inf')
    ok = (r['effect_added'] == 'contact_stiffness' and r['chi2_after'] <= 0.5 * r['chi2_before']
          and err <= 3.0 * s_pack)
    return ok, ('named %s at %s (truth contact_stiffness %g): strength error %.3g = %.2f x the tool\'s packing-'
                'equivalent strength %.3g (required <= 3); the full validation\'s 25 %% criterion: %s' % (
                    r['effect_added'], r['strength_fitted'], truth, err, err / s_pack, s_pack,
                    'met' if err <= 0.25 * truth else 'NOT met at this run size (%.0f %%)' % (100 * err / truth)))


# Checked: the right effect, the weighted error at least halved, and the strength within 3 of the tool's own
# packing-equivalent strengths of the truth (its error bar must be honest). The full validation's 25 % strength
# criterion is printed but not asserted here: at 300 particles the packing scatter alone moves the strength by more
# than that (results/closure/validation.md).
case('undeclared_stiffness', ['--effect', 'contact_stiffness', '--strength', str(truth), '--seed', '10069',
                              '--noise-seed', '5'], stiffness_found)
case('control_none', ['--effect', 'none', '--seed', '10067', '--noise-seed', '4'],
     lambda r: (r['effect_added'] == '', 'added "%s"' % r['effect_added']))
sys.exit(exit_code())
