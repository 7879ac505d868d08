"""The closure tool's logic against fake_lmp.py, a closed-form stand-in for lmp whose effects are known exactly:
1. an undeclared catalog effect on an unseen packing is named, its strength recovered within 25 %, the weighted
   error at least halved (the tool's own validation checks, against the truth it is not told);
2. data without an effect get none, nor does a residual within noise, whose shape is tested (a systematic one is
   reported along its catalog direction, a noise-like one is not);  3. an effect outside the catalog ends unexplained; a hidden variable that acts
   in the preparation (fake_triaxial.cfg with a preparation stage) is applied to the truth run's preparation and the report states the
   truth's and the baseline's porosity;
4. a repeated analysis computes nothing (cache), a changed include file or model binary recomputes everything; a
   restricted catalog or a strength given as 0 reuses the runs (counted by fake_lmp), a changed strength does not;
5. the strength guard is the Student-t quantile of K-1 degrees of freedom (computed here by integrating the t
   density), for the single effect and for a pair's second one;
6. the reports name paths relative to the working directory (the repository top here), not the machine's folders.

usage: python3 -m pytest run_fake_checks.py --closure DSPILE_CLOSURE   (the dspile-closure executable)
The analyses run once each, on first use, into one folder with one cache (module fixtures).
"""
import csv as csvmod
import json
import math
import os
import re
import shutil
import subprocess

import pytest

from dspile_checks import option
from fake_lmp import curve, packing_scatter   # fake_lmp's closed form (this folder: pytest puts it on sys.path)

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.normpath(os.path.join(HERE, '..', '..'))
CFG = os.path.join(HERE, 'fake_triaxial.cfg')
SMALL = ['--set', 'N=300', '--set', 'eps_end=0.10', '--jobs', '2', '--set', 'search.seeds=10007 10009 10037 10039 10099 10103']
SEEDS = [int(x) for x in SMALL[-1].split('=')[1].split()]
K = len(SEEDS)
PAIR = ['--effect', 'shape_rolling,contact_stiffness', '--strength', '0.1,1.0', '--seed', '10069', '--noise-seed', '5']
# the validations (folder name: set-up (None: fake_triaxial.cfg, else the fixture's derived set-up), arguments)
VALIDATIONS = {
    'shape_rolling': (None, ['--effect', 'shape_rolling', '--strength', '0.2', '--seed', '10061', '--noise-seed', '5']),
    'contact_stiffness': (None, ['--effect', 'contact_stiffness', '--strength', '0.5', '--seed', '10069',
                                 '--noise-seed', '5']),
    'none': (None, ['--effect', 'none', '--seed', '10079']),
    'hidden': (None, ['--effect', 'hidden:eff_xkratio', '--strength', '0.6', '--seed', '10091']),
    # packing 10141 with a small out-of-catalog change (kn/ks x 1.03) is within noise
    'within_noise': (None, ['--effect', 'hidden:eff_xkratio', '--strength', '0.03', '--seed', '10141']),
    # a catalog effect too small to lift chi2 above the noise level, but systematic: the shape test names it
    'stiffness_small': (None, ['--effect', 'contact_stiffness', '--strength', '0.15', '--seed', '10069',
                               '--noise-seed', '5']),
    # two catalog effects at once (shape 0.1 and stiffness 1.0 on packing 10069)
    'pair': (None, PAIR + ['--set', 'search.max_effects=2']),
    'pair_single': (None, PAIR),
    'prep': ('prep', ['--effect', 'hidden:fric_prep', '--strength', '0.03', '--seed', '10093']),
    'dens': ('dens', ['--effect', 'initial_density', '--strength', '-0.07', '--seed', '10093']),
    'dens_w': ('dens_expected', ['--effect', 'initial_density', '--strength', '-0.07', '--seed', '10093']),
}


def runs_made():
    """model runs fake_lmp has made so far (its FAKE_LMP_COUNTER file, set by the `tmp` fixture)"""
    f = os.environ['FAKE_LMP_COUNTER']
    return sum(1 for _ in open(f)) if os.path.exists(f) else 0


def student_t_quantile(z, nu):
    """q with P(|T| <= q) = P(|Z| <= z) for Student's t with nu degrees of freedom: the t density integrated by
    Simpson's rule, bisection on q (independent of the tool's series)"""
    c = math.exp(math.lgamma((nu + 1) / 2) - math.lgamma(nu / 2)) / math.sqrt(nu * math.pi)

    def pdf(x):
        return c * (1 + x * x / nu) ** (-(nu + 1) / 2)

    def mass(q, n=2000):
        h = q / n
        return 2 * h / 3 * sum((1 if i in (0, n) else 4 if i % 2 else 2) * pdf(i * h) for i in range(n + 1))
    want, lo, hi = math.erf(z / math.sqrt(2)), 0.0, 50.0
    for _ in range(50):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if mass(mid) < want else (lo, mid)
    return (lo + hi) / 2


# the guard of a strength against packing scatter: the Student-t quantile of K - 1 degrees of freedom at the normal
# z = 2's two-sided confidence (s_pack is estimated from the K packings)
T_REF = student_t_quantile(2.0, K - 1)


def tool(closure, args, out):
    # run from the repository top, as doc/closure.md does (the reports name paths relative to it)
    r = subprocess.run([closure] + args + ['--out', out], capture_output=True, text=True, cwd=TOP)
    rep = os.path.join(TOP, out, 'closure_report.json')   # out may be relative to TOP
    return r, (json.load(open(rep)) if os.path.exists(rep) else None)


@pytest.fixture(scope='module')
def closure(request):
    return option(request.config, 'closure', 'the dspile-closure executable')


@pytest.fixture(scope='module')
def tmp(tmp_path_factory):
    folder = str(tmp_path_factory.mktemp('closure_fake'))
    os.environ['FAKE_LMP_COUNTER'] = os.path.join(folder, 'fake_lmp_runs.log')  # fake_lmp counts its runs there
    return folder


@pytest.fixture(scope='module')
def setups(tmp):
    """fake_triaxial.cfg and the set-ups derived from it: `prep` with a preparation stage, as
    closure/setups/triaxial.cfg has, and the preparation friction taken out of the parameters, so that the
    validation can hide it (fake_lmp makes porosity 0.386 + 0.3 (fric_prep - 0.1), denser is stronger); `dens`
    with the initial density as a catalog effect acting in the preparation (its section taken from
    closure/setups/triaxial.cfg); `dens_expected` the same with a deliberately set expected range that excludes
    the truth; `dens_nodata` `dens` with a data file that does not exist"""
    paths = {None: CFG}
    text = open(CFG).read().replace(' -var fric_prep ${fric_prep}', '').replace('\nfric_prep = 0.30\n', '\n')
    text = text.replace('= ../../', '= ' + TOP + '/').replace('lmp = fake_lmp.py', 'lmp = ' + os.path.join(HERE, 'fake_lmp.py'))
    text = text.replace('[params]', 'prepare_overrides = eps_end=0.0001\nprepare_output = packing.data\n'
                        'prepare_pass = prepare=read packing=${prepared}\n\n[params]', 1)
    real_cfg = open(os.path.join(TOP, 'closure', 'setups', 'triaxial.cfg')).read()
    dens_section = real_cfg[real_cfg.index('[effect initial_density]'):real_cfg.index('[search]')]
    section = re.sub(r'expected_min = .*', 'expected_min = 0.0', dens_section)
    section = re.sub(r'expected_max = .*', 'expected_max = 0.05', section)
    section = re.sub(r'expected_source = .*', 'expected_source = a range set to exclude the truth (test)', section)
    dens = text.replace('[search]', dens_section + '[search]')
    for name, body in (('prep', text), ('dens', dens), ('dens_expected', text.replace('[search]', section + '[search]')),
                       ('dens_nodata', dens.replace('data = ' + TOP + '/data/', 'data = /nonexistent/'))):
        paths[name] = os.path.join(tmp, f'fake_triaxial_{name}.cfg')
        open(paths[name], 'w').write(body)
    return paths


@pytest.fixture(scope='module')
def validated(closure, tmp, setups):
    """validated(name): the validation `name` of VALIDATIONS (run once, on first use): (completed process, report
    or None)"""
    done = {}

    def get(name):
        if name not in done:
            setup, args = VALIDATIONS[name]
            base = ['validate', '--setup', setups[setup], '--cache', os.path.join(tmp, 'cache'), '--grid', '0.25']
            done[name] = tool(closure, base + SMALL + args, os.path.join(tmp, name))
        return done[name]
    return get


def summary(rep, r):
    return rep and 'named %s, strength %s, chi2 %.3g -> %.3g' % (rep['effect_added'], rep['strength_fitted'],
                                                              rep['chi2_before'], rep['chi2_after']) or r.stderr[-500:]


@pytest.mark.parametrize('name', ['shape_rolling', 'contact_stiffness'])
def test_undeclared_effect_found(validated, name):
    r, rep = validated(name)
    v = rep and rep['validation']
    print(summary(rep, r))
    assert r.returncode == 0 and v and v['passed'], f'undeclared {name} not found: {summary(rep, r)}'


def test_strength_guard_is_student_t(validated):
    # the tool's series is within 1 % of the integrated quantile for 3 or more degrees of freedom
    r, rep = validated('shape_rolling')
    factor = rep and rep.get('strength_guard_factor')
    print('tool %s, integration %.4f (K - 1 = %d)' % (factor, T_REF, K - 1))
    assert factor is not None and abs(factor / T_REF - 1) < 0.01, \
        f'strength guard: {factor} is not the Student-t quantile of K-1 = {K - 1} degrees of freedom ({T_REF:.4f})'


def test_control_gets_no_effect(validated):
    r, rep = validated('none')
    detail = rep and 'verdict %s, chi2 %.3g, noise level %.3g' % (rep['verdict'], rep['chi2_before'],
                                                                 rep['noise_limit_chi2']) or r.stderr[-500:]
    print(detail)
    assert r.returncode == 0 and rep and rep['validation']['passed'], f'control: {detail}'


def test_report_paths_relative_to_the_working_directory(validated, closure, tmp):
    # the set-up was given by its absolute path and lies inside the working directory (the repository top): the
    # report names it, the data, the inputs and the program relative to it; the repository's folder is nowhere in it
    r, rep = validated('none')
    md = open(os.path.join(tmp, 'none', 'closure_report.md')).read() if rep else ''
    program = os.path.relpath(closure, TOP) if closure.startswith(TOP + os.sep) else 'build/closure/dspile-closure'
    detail = rep and 'setup_file %s, input %s, command %s' % (rep['setup_file'], rep['params']['input'],
                                                             rep['command'][:70]) or r.stderr[-500:]
    print(detail)
    assert rep and rep['setup_file'] == 'tests/closure/fake_triaxial.cfg' and \
        rep['params']['input'] == 'inputs/in.triaxial' and rep['command'].startswith(program + ' validate ') and \
        ' --setup tests/closure/fake_triaxial.cfg ' in rep['command'] and \
        TOP + os.sep not in json.dumps(rep) and TOP + os.sep not in md, \
        f'report paths are not relative to the working directory, or the repository folder is named: {detail}'


def test_out_of_catalog_effect_ends_unexplained(validated):
    r, rep = validated('hidden')
    detail = rep and 'verdict %s, best %s' % (rep['verdict'], rep['candidates'][0]['name']) or r.stderr[-500:]
    print(detail)
    assert r.returncode == 0 and rep and rep['validation']['passed'], f'out-of-catalog effect: {detail}'


def test_out_of_catalog_effect_detectable_and_counted(validated):
    r, rep = validated('hidden')
    v = rep and rep['validation']
    detail = v and 'hidden change chi2 %.4g, detectable size %.4g' % (v['chi2_hidden_change'],
                                                                     v['detectable_limit_chi2']) or ''
    print(detail)
    assert v and v['detectable'] is True and v['chi2_hidden_change'] > v['detectable_limit_chi2'] and \
        [c['passed'] for c in v['checks']] == [True], f'out-of-catalog effect kn/ks x1.6 not counted: {detail}'


def test_residual_within_noise_gets_no_effect(validated):
    # a residual within noise gets no effect, even where a candidate would lower the criterion (the code before
    # this check added loading_rate there)
    r, rep = validated('within_noise')
    detail = rep and 'chi2 %.4g, noise level %.4g, best dBIC %.3g (%s), added %r, verdict %s' % (
        rep['chi2_before'], rep['noise_limit_chi2'], rep['candidates'][0]['delta_BIC'],
        rep['candidates'][0]['name'], rep['effect_added'], rep['verdict']) or r.stderr[-500:]
    print(detail)
    assert rep and rep['chi2_before'] <= rep['noise_limit_chi2'] and \
        min(c['delta_BIC'] for c in rep['candidates']) < 0 and rep['effect_added'] == '' and \
        rep['verdict'] == 'no_effect_needed', f'residual within noise: {detail}'


def shape_p(rep):
    """the shape test's p-value recomputed from the report's candidates (here, not by the tool): the best chi2 drop
    along a candidate with signature/noise >= 3 (the set-up's signature_snr_min), chi2 with one degree of freedom,
    times the number of candidates compared (the report's numbers carry 6 digits: p agrees to 1e-3)"""
    drops = [rep['chi2_before'] - c['chi2_linearised'] for c in rep['candidates'] if c['signature_snr'] >= 3.0]
    return min(1.0, len(drops) * math.erfc(math.sqrt(max(max(drops), 0.0) / 2))), len(drops)


def test_control_within_noise_has_a_noise_like_shape(validated):
    # the control's residual (no effect) is within noise and its shape is noise-like: no shape warning (its best
    # direction, surface roughness, removes 5.75 of chi2 53: p 0.066 over 4 directions, and its strength is inside
    # the packing guard)
    r, rep = validated('none')
    st = rep and rep.get('shape_test')
    detail = st and 'chi2 %.4g (noise level %.4g), best direction %s, drop %.3g, p %.3g' % (
        rep['chi2_before'], rep['noise_limit_chi2'], st['effect'], st['chi2_drop'], st['p']) or r.stderr[-500:]
    print(detail)
    assert rep and rep['chi2_before'] <= rep['noise_limit_chi2'] and st and st['significant'] is False and \
        abs(st['p'] - shape_p(rep)[0]) <= 1e-3 * shape_p(rep)[0], f'control shape: {detail}'


def test_systematic_residual_within_noise_is_reported(validated, tmp):
    # contact_stiffness 0.15 (a third of the validated 0.5) keeps chi2 under the noise level: no effect is added (the
    # verdict rule), but the report says that the residual lies along contact_stiffness, with the p-value computed
    # here
    r, rep = validated('stiffness_small')
    st = rep and rep.get('shape_test')
    p, m = shape_p(rep) if rep else (None, 0)
    detail = st and 'verdict %s, chi2 %.4g (noise level %.4g), direction %s, drop %.3g, p %.3g (here %.3g over %d)' % (
        rep['verdict'], rep['chi2_before'], rep['noise_limit_chi2'], st['effect'], st['chi2_drop'], st['p'], p, m) \
        or r.stderr[-500:]
    print(detail)
    md = open(os.path.join(tmp, 'stiffness_small', 'closure_report.md')).read() if rep else ''
    assert rep and rep['verdict'] == 'no_effect_needed' and rep['chi2_before'] <= rep['noise_limit_chi2'] and \
        st['significant'] is True and st['effect'] == 'contact_stiffness' and \
        abs(st['p'] - p) <= 1e-3 * p and p < math.erfc(2 / math.sqrt(2)) and st['directions'] == m and \
        'Warning (shape):' in md and 'contact_stiffness' in md, f'systematic residual within noise: {detail}'


def test_change_below_detectable_size_not_counted(validated, tmp):
    # that hidden change is smaller than what the packing scatter and the data's uncertainty let through: reported
    # as not detectable, neither pass nor failure (it was once counted as a failed validation)
    r, rep = validated('within_noise')
    v = rep and rep['validation']
    detail = v and 'hidden change chi2 %.4g, detectable size %.4g, exit %d' % (
        v['chi2_hidden_change'], v['detectable_limit_chi2'], r.returncode) or r.stderr[-500:]
    print(detail)
    assert r.returncode == 0 and v and v['passed'] and v['detectable'] is False and \
        v['chi2_hidden_change'] <= v['detectable_limit_chi2'] and \
        [(c['passed'], c.get('status')) for c in v['checks']] == [(None, 'not_detectable')] and \
        'NOT DETECTABLE' in open(os.path.join(tmp, 'within_noise', 'closure_report.md')).read(), \
        f'hidden kn/ks x1.03: not reported as not detectable: {detail}'


def test_two_effects_recovered_as_pair(validated):
    # with search.max_effects 2 the pair is named and both strengths recovered
    r, rep = validated('pair')
    v = rep and rep['validation']
    detail = rep and 'added %s, chi2 %.4g -> single %.4g -> pair %.4g' % (
        ', '.join('%s %.4g' % (e['name'], e['strength']) for e in rep['effects_added']), rep['chi2_before'],
        rep['chi2_single_effect'], rep['chi2_after']) or r.stderr[-500:]
    print(detail)
    assert r.returncode == 0 and v and v['passed'] and \
        sorted(e['name'] for e in rep['effects_added']) == ['contact_stiffness', 'shape_rolling'], \
        f'two effects at once (shape 0.1, stiffness 1.0) with max_effects 2: {detail}'


def test_pair_second_effect_passed_the_student_t_guard(validated):
    # the second effect passed the single effect's guard: its linearised joint strength (the pair fit's first
    # point) above the same Student-t factor times its packing-equivalent strength and standard error
    r, rep = validated('pair')
    second = rep and rep['pair_tried'] and [c for c in rep['candidates'] if c['name'] == rep['pair_tried']][0]
    detail = second and '%s %.4g > %s x max(%.4g, %.4g)' % (
        second['name'], rep['pair_points'][0]['strength_2'], rep.get('strength_guard_factor'),
        second['strength_packing_equivalent'], second['strength_std_error']) or r.stderr[-500:]
    print(detail)
    assert second and rep.get('strength_guard_factor') is not None and \
        abs(rep['strength_guard_factor'] / T_REF - 1) < 0.01 and \
        abs(rep['pair_points'][0]['strength_2']) > rep['strength_guard_factor'] * max(
            second['strength_packing_equivalent'], second['strength_std_error']), \
        f'pair: the second effect did not pass the single effect\'s Student-t guard ({T_REF:.4f}): {detail}'


def test_two_effects_with_one_allowed_partly_explained(validated):
    # with one effect (the default) the same data end partly explained
    r, rep = validated('pair_single')
    detail = rep and 'added %s, verdict %s, chi2 %.4g' % (rep['effect_added'], rep['verdict'], rep['chi2_after']) \
        or r.stderr[-500:]
    print(detail)
    assert rep and len(rep['effects_added']) == 1 and rep['verdict'] == 'partly_explained' and \
        rep['pair_points'] == [], f'the same data with one effect only: {detail}'


def test_figure_written(validated, tmp):
    validated('hidden')
    size = os.path.getsize(os.path.join(tmp, 'hidden', 'closure.png'))
    assert size > 10000, f'closure.png of the hidden analysis has {size} bytes'


def test_hidden_preparation_friction_reaches_the_preparation(validated):
    # a hidden variable that acts while the packing is made (the preparation friction) must reach the truth run's
    # own preparation
    r, rep = validated('prep')
    v = rep and rep['validation']
    detail = v and f"truth {v['truth_porosity']}, baseline {v['baseline_porosity']}" or r.stderr[-500:]
    print(detail)
    assert v and abs(v['truth_porosity'] - 0.365) < 1e-6 and abs(v['baseline_porosity'] - 0.386) < 1e-6, \
        f'hidden preparation friction: truth run not prepared with it (porosity 0.365), baseline without (0.386): {detail}'


def test_hidden_preparation_friction_in_the_data(validated):
    r, rep = validated('prep')
    detail = rep and f"verdict {rep['verdict']}, chi2 {rep['chi2_before']:.3g}, noise level {rep['noise_limit_chi2']:.3g}" \
        or r.stderr[-500:]
    print(detail)
    assert rep and rep['verdict'] != 'no_effect_needed' and rep['chi2_before'] > rep['noise_limit_chi2'], \
        f'hidden preparation friction: the data do not carry the density difference: {detail}'


def test_hidden_density_difference_recovered(validated):
    # a density difference hidden in the data (strength -0.07: porosity 0.386 - 0.3 x 0.07 = 0.365 in fake_lmp)
    # must be named and its strength recovered within 25 %
    r, rep = validated('dens')
    v = rep and rep['validation']
    print(summary(rep, r))
    assert r.returncode == 0 and v and v['passed'] and rep['effect_added'] == 'initial_density', \
        f'hidden density difference (eff_dens -0.07) not recovered: {summary(rep, r)}'


def test_density_effect_report_states_porosities(validated):
    r, rep = validated('dens')
    v = rep and rep['validation']
    detail = v and f"truth {v['truth_porosity']}, baseline {v['baseline_porosity']}" or ''
    assert v and abs(v['truth_porosity'] - 0.365) < 1e-6 and abs(v['baseline_porosity'] - 0.386) < 1e-6, \
        f"density effect: the report does not state the truth run's porosity (0.365) and the baseline's (0.386): {detail}"


def test_density_fit_inside_expected_range_no_warning(validated):
    r, rep = validated('dens')
    assert rep and rep['warnings'] == [], f"density effect: {rep and 'warnings %s' % rep['warnings'] or r.stderr[-500:]}"


def test_density_fit_outside_expected_range_warned(validated, tmp):
    # the same analysis (all runs from the cache) with a deliberately set expected range that excludes the truth
    r, rep = validated('dens_w')
    w = rep and rep['warnings']
    md = os.path.exists(os.path.join(tmp, 'dens_w', 'closure_report.md')) and \
        open(os.path.join(tmp, 'dens_w', 'closure_report.md')).read() or ''
    detail = w and w[0]['text'] or (r.stderr[-500:] if r else '')
    print(detail)
    assert w and len(w) == 1 and w[0]['effect'] == 'initial_density' and w[0]['expected_min'] == 0.0 and \
        w[0]['expected_max'] == 0.05 and abs(w[0]['strength'] - rep['strength_fitted']) < 1e-9 and \
        'below the expected range [0, 0.05]' in w[0]['text'] and 'exclude the truth' in w[0]['text'] and \
        '**Warning:** ' + w[0]['text'] in md, \
        f'density effect: a fit outside the expected range [0, 0.05] is not warned of (JSON and markdown): {detail}'


# predict: the fitted model of a report folder at another confining stress, against fake_lmp's closed form
@pytest.fixture(scope='module')
def predict(closure, tmp):
    def run(args, out):
        r = subprocess.run([closure, 'predict'] + args + ['--out', os.path.join(tmp, out),
                                                          '--cache', os.path.join(tmp, 'cache')] + SMALL,
                           capture_output=True, text=True, cwd=TOP)
        pj = os.path.join(tmp, out, 'prediction.json')
        if r.returncode or not os.path.exists(pj):
            return r, None, None
        rows = [row for row in csvmod.DictReader(l for l in open(os.path.join(tmp, out, 'prediction.csv'))
                                                 if not l.startswith('#'))]
        return r, json.load(open(pj)), rows
    return run


def against(rows, v):
    # the prediction is the mean (and sample standard deviation) over the set-up's packings: the closed form
    # averaged over the same packings' scatter (fake_lmp.packing_scatter) is its exact truth, to the 6 digits
    # fake_lmp writes. (The closed form of the zero-scatter packing is not: fake_lmp's dilatancy scatter is
    # 0.93 +- 0.16 on these six seeds, not 0 +- 1, and that curve lies 0.4 % off in eps_v at 10 %.) Also the
    # closed form at the set-ups' 50 kPa, to show that the override acted.
    per_seed = [curve(v, packing_scatter(sd)) for sd in SEEDS]
    at50 = [curve(dict(v, p_conf=50000.0), packing_scatter(sd)) for sd in SEEDS]
    worst, moved = 0.0, 1e300
    for j, row in enumerate(rows):
        for col, i in (('stress_ratio', 1), ('eps_v_pct', 2)):
            vals = [c[j][i] for c in per_seed]
            mean = sum(vals) / K
            std = (sum((x - mean) ** 2 for x in vals) / (K - 1)) ** 0.5
            tol = 2e-5 * max(1.0, abs(mean))
            worst = max(worst, abs(float(row[col]) - mean) / tol, abs(float(row[col + '_std']) - std) / tol)
            if j == len(rows) - 1:
                moved = min(moved, abs(sum(c[j][i] for c in at50) / K - mean) / tol)
    return len(rows) == len(per_seed[0]) and \
        all(abs(float(r_['eps_a_pct']) - t[0]) < 1e-9 for r_, t in zip(rows, per_seed[0])), worst, moved


def test_predict_fitted_model_at_98kPa(validated, predict, tmp):
    validated('shape_rolling')
    fitted = json.load(open(os.path.join(tmp, 'shape_rolling', 'closure_report.json')))['strengths_after']
    r, pj, rows = predict(['--setup', CFG, '--report', os.path.join(tmp, 'shape_rolling'), '--set', 'p_conf=98000'],
                          'pred')
    ok = pj and against(rows, dict(fitted, p_conf=98000.0, eps_end=0.10))
    detail = ok and 'worst deviation %.3g of the allowed 2e-5 (relative), 50 kPa curve at the end %.3g of it; strengths %s' % (
        ok[1], ok[2], pj['strengths']) or r.stderr[-500:]
    print(detail)
    assert ok and ok[0] and ok[1] <= 1.0 and ok[2] > 1.0 and pj['strengths'] == fitted and \
        pj['overrides'].get('p_conf') == '98000' and pj['model'] == 'fitted', \
        'predict: the fitted model (shape %.4g) at p_conf 98 kPa: mean and std over the packings are not the closed ' \
        'form\'s, or the 50 kPa curve is: %s' % (fitted.get('eff_shape', float('nan')), detail)


@pytest.fixture(scope='module')
def baseline_prediction(predict):
    return predict(['--setup', CFG, '--baseline', '--set', 'p_conf=98000'], 'pred_base')


def test_predict_baseline_is_closed_form(baseline_prediction):
    r, pj, rows = baseline_prediction
    ok = pj and against(rows, {'p_conf': 98000.0, 'eps_end': 0.10})
    detail = ok and 'worst deviation %.3g of the allowed' % ok[1] or r.stderr[-500:]
    print(detail)
    assert ok and ok[0] and ok[1] <= 1.0 and pj['strengths'] == {} and pj['model'] == 'baseline', \
        f'predict --baseline: the Table 1 model at 98 kPa is not the closed form without effects: {detail}'


def test_predict_from_report_without_fit_is_baseline(validated, predict, baseline_prediction, tmp):
    validated('none')
    base_rows = baseline_prediction[2]
    r, pj, rows = predict(['--setup', CFG, '--report', os.path.join(tmp, 'none'), '--set', 'p_conf=98000'], 'pred_none')
    assert pj and pj['strengths'] == {} and rows == base_rows, \
        'predict from a report without a fit: not the baseline prediction: ' + \
        (pj and 'strengths %s, same rows as --baseline: %s' % (pj['strengths'], rows == base_rows) or r.stderr[-500:])


def test_predict_density_fit_porosity_data_not_read(validated, predict, setups, tmp):
    # a preparation-stage fit: each packing's porosity in prediction.json; and the data file is never read
    validated('dens')
    r, pj, rows = predict(['--setup', setups['dens_nodata'], '--report', os.path.join(tmp, 'dens')], 'pred_dens')
    s_dens = json.load(open(os.path.join(tmp, 'dens', 'closure_report.json')))['strengths_after'].get('eff_dens', 0.0)
    detail = pj and 'porosity %s' % pj['porosity'] or r.stderr[-500:]
    print(detail)
    assert pj and len(pj['porosity']) == K and all(abs(p - (0.386 + 0.3 * s_dens)) < 2e-6 for p in pj['porosity'].values()), \
        'predict: the density fit (eff_dens %.4g) does not give each packing porosity 0.386 + 0.3 eff_dens, or the ' \
        'set-up\'s data file (absent) was read: %s' % (s_dens, detail)


@pytest.mark.parametrize('name, args, want', [
    ('neither --report nor --baseline', ['--setup', CFG], 'exactly one of --report DIR'),
    ('both --report and --baseline', ['--setup', CFG, '--baseline', '--report', '{tmp}'], 'exactly one of --report DIR'),
    ('a report folder without closure_report.json', ['--setup', CFG, '--report', '{tmp}'], 'closure_report.json'),
    ('an unknown --set key', ['--setup', CFG, '--baseline', '--set', 'p_cnof=98000'], "'p_cnof' is not a [params] key"),
    ('a fitted effect the set-up does not have', ['--setup', CFG, '--report', '{tmp}/dens'],
     'strengths_after.eff_dens is not an effect variable')],
    ids=['no_report_nor_baseline', 'report_and_baseline', 'report_without_json', 'unknown_set_key',
         'fitted_effect_not_in_setup'])
def test_predict_bad_arguments_clear_error(validated, predict, tmp, name, args, want):
    if '{tmp}/dens' in args:
        validated('dens')
    r, pj, rows = predict([a.replace('{tmp}', tmp) for a in args], 'pred_bad')
    first = r.stderr.strip().splitlines()[0] if r.stderr.strip() else 'exit %d' % r.returncode
    print(first)
    assert r.returncode == 1 and pj is None and 'ERROR' in r.stderr and want in r.stderr, \
        f'predict, bad arguments ({name}): no clear error with {want!r}: {first}'


def fitted_report(tmp, name, strengths):
    """a report folder whose closure_report.json holds only these fitted strengths (what predict reads)"""
    folder = os.path.join(tmp, name)
    os.makedirs(folder, exist_ok=True)
    json.dump({'strengths_after': strengths}, open(os.path.join(folder, 'closure_report.json'), 'w'))
    return folder


# cache keys: only the variables that change the physics. The validations ran the baseline and the shape probe (0.1)
# on the six packings with the full catalog (every other effect variable given as 0); a restricted catalog, or a
# strength given as 0, must reuse those runs, and fake_lmp must not be started at all
@pytest.mark.parametrize('name, args, want_runs', [
    ('baseline, catalog restricted to shape_rolling', ['--baseline', '--set', 'effects=shape_rolling'], 0),
    ('shape 0.1, catalog restricted to shape and stiffness',
     ['--report', ('rep_shape', {'eff_shape': 0.1}), '--set', 'effects=shape_rolling,contact_stiffness'], 0),
    ('shape 0.1 with stiffness given as 0', ['--report', ('rep_shape_stiff0', {'eff_shape': 0.1, 'eff_stiff': 0.0})], 0),
    ('shape 0.100001 (a changed strength)', ['--report', ('rep_shape_changed', {'eff_shape': 0.100001})], K),
    ('the baseline at p_conf 50001 Pa (a changed parameter)', ['--baseline', '--set', 'p_conf=50001'], K)],
    ids=['baseline_restricted', 'shape_restricted', 'stiffness_zero', 'strength_changed', 'parameter_changed'])
def test_cache_key_only_physics(validated, predict, tmp, name, args, want_runs):
    validated('shape_rolling')   # the baseline and the shape probes on the search packings, full catalog
    args = [fitted_report(tmp, *a) if isinstance(a, tuple) else a for a in args]
    n0 = runs_made()
    r, pj, rows = predict(['--setup', CFG] + args, 'pred_key')
    made = runs_made() - n0
    detail = pj and 'fake_lmp started %d times; done %d reused %d' % (made, pj['runs_done'], pj['runs_reused']) \
        or r.stderr[-500:]
    print(detail)
    assert pj and made == want_runs and pj['runs_done'] == want_runs and pj['runs_reused'] == K - want_runs, \
        f'cache key: {name}: wanted {want_runs} model runs ({"all reused" if want_runs == 0 else "rerun"}): {detail}'


def test_repeated_analysis_reuses_every_run(validated, closure, tmp, setups):
    # cache: the same analysis again runs nothing
    validated('none')
    r, rep = tool(closure, ['validate', '--setup', CFG, '--cache', os.path.join(tmp, 'cache'), '--grid', '0.25'] +
                  SMALL + VALIDATIONS['none'][1], os.path.join(tmp, 'none_again'))
    assert rep and rep['runs_done'] == 0 and rep['runs_reused'] > 0, 'repeated analysis: ' + \
        (rep and 'done %d reused %d' % (rep['runs_done'], rep['runs_reused']) or r.stderr[-500:])


@pytest.fixture(scope='module')
def private(closure, tmp):
    """cache invalidation: a private copy of the inputs and the model, and the analysis run on it first"""
    priv = os.path.join(tmp, 'priv')
    shutil.copytree(os.path.join(TOP, 'inputs'), os.path.join(priv, 'inputs'))
    shutil.copy(os.path.join(HERE, 'fake_lmp.py'), os.path.join(priv, 'fake_lmp.py'))
    text = open(CFG).read().replace('= ../../inputs', '= ./inputs')
    text = text.replace('data = ../../data', 'data = ' + os.path.join(TOP, 'data'))
    text = text.replace('plot_script = ../../closure', 'plot_script = ' + os.path.join(TOP, 'closure'))
    open(os.path.join(priv, 'setup.cfg'), 'w').write(text)
    run = ['run', '--setup', os.path.join(priv, 'setup.cfg'), '--cache', os.path.join(priv, 'cache'),
           '--set', 'effects=shape_rolling'] + SMALL
    r, first = tool(closure, run, os.path.join(priv, 'o1'))
    assert first, 'the first analysis on the private copy wrote no report: ' + r.stderr[-500:]
    return priv, run, first


def test_changed_include_file_nothing_reused(closure, private):
    priv, run, first = private
    with open(os.path.join(priv, 'inputs', 'include', 'material_rrlinear.in'), 'a') as f:
        f.write('# a changed include\n')
    r, second = tool(closure, run, os.path.join(priv, 'o2'))
    assert second and second['runs_done'] == first['runs_done'], 'changed include file: ' + \
        (second and 'done %d reused %d (first analysis: done %d)' % (second['runs_done'], second['runs_reused'],
                                                                    first['runs_done']) or r.stderr[-500:])


def test_changed_model_binary_nothing_reused(closure, private):
    priv, run, first = private
    with open(os.path.join(priv, 'fake_lmp.py'), 'a') as f:
        f.write('# another build of the model binary\n')
    r, third = tool(closure, run, os.path.join(priv, 'o3'))
    assert third and third['runs_done'] == first['runs_done'], 'changed model binary: ' + \
        (third and 'done %d reused %d' % (third['runs_done'], third['runs_reused']) or r.stderr[-500:])


def test_every_project_input_can_be_hashed(closure, private):
    # The cache key hashes each input with the files it includes. in.hload includes files of its own run folder
    # through string variables (${ck_dir}/..., ${cpl_file}); they are outputs, not inputs, and must not stop the
    # key. The fake model runs, but the key walks the project's three real inputs.
    priv, run, first = private
    text = open(os.path.join(priv, 'setup.cfg')).read()
    line = next(l for l in text.splitlines() if l.startswith('hashed_inputs'))
    text = text.replace(line, 'hashed_inputs = ./inputs/in.triaxial ./inputs/in.hload ./inputs/in.density')
    open(os.path.join(priv, 'setup_all_inputs.cfg'), 'w').write(text)
    args = [a if not a.endswith('setup.cfg') else os.path.join(priv, 'setup_all_inputs.cfg') for a in run]
    # a new cache, named relative to the working directory as doc/closure.md does: each run is given its folder
    # by an absolute path, since it runs inside it
    cache = args.index('--cache') + 1
    args[cache] = os.path.relpath(os.path.join(priv, 'cache_all_inputs'), TOP)
    r, rep = tool(closure, args, os.path.relpath(os.path.join(priv, 'o_all_inputs'), TOP))
    assert 'unknown variables' not in r.stderr, r.stderr[-800:]
    assert rep and rep['runs_done'] == first['runs_done'], 'all inputs hashed: ' + r.stderr[-800:]
