#!/usr/bin/env python3
"""The closure tool's logic against fake_lmp.py, a closed-form stand-in for lmp whose effects are known exactly:
1. an undeclared catalog effect on an unseen packing is named, its strength recovered within 25 %, the weighted
   error at least halved (the tool's own validation checks, against the truth it is not told);
2. data without an effect get none, nor does a residual within noise;  3. an effect outside the catalog ends unexplained; a hidden variable that acts
   in the preparation (fake_triaxial.cfg with a preparation stage) is applied to the truth run's preparation and the report states the
   truth's and the baseline's porosity;
4. a repeated analysis computes nothing (cache), a changed include file or model binary recomputes everything; a
   restricted catalog or a strength given as 0 reuses the runs (counted by fake_lmp), a changed strength does not;
5. the strength guard is the Student-t quantile of K-1 degrees of freedom (computed here by integrating the t
   density), for the single effect and for a pair's second one;
6. the reports name paths relative to the working directory (the repository top here), not the machine's folders.

usage: run_fake_checks.py DSPILE_CLOSURE   (the dspile-closure executable)
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'support'))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))   # fake_lmp's closed form
from dspile_checks import arguments, check, exit_code  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.normpath(os.path.join(HERE, '..', '..'))
SMALL = ['--set', 'N=300', '--set', 'eps_end=0.10', '--jobs', '2', '--set', 'search.seeds=10007 10009 10037 10039 10099 10103']
CLOSURE = None   # the dspile-closure executable (command line)


def runs_made():
    """model runs fake_lmp has made so far (its FAKE_LMP_COUNTER file)"""
    f = os.environ['FAKE_LMP_COUNTER']
    return sum(1 for _ in open(f)) if os.path.exists(f) else 0


def student_t_quantile(z, nu):
    """q with P(|T| <= q) = P(|Z| <= z) for Student's t with nu degrees of freedom: the t density integrated by
    Simpson's rule, bisection on q (independent of the tool's series)"""
    c = math.exp(math.lgamma((nu + 1) / 2) - math.lgamma(nu / 2)) / math.sqrt(nu * math.pi)
    pdf = lambda x: c * (1 + x * x / nu) ** (-(nu + 1) / 2)

    def mass(q, n=2000):
        h = q / n
        return 2 * h / 3 * sum((1 if i in (0, n) else 4 if i % 2 else 2) * pdf(i * h) for i in range(n + 1))
    want, lo, hi = math.erf(z / math.sqrt(2)), 0.0, 50.0
    for _ in range(50):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if mass(mid) < want else (lo, mid)
    return (lo + hi) / 2


def tool(args, out):
    # run from the repository top, as doc/closure.md does (the reports name paths relative to it)
    r = subprocess.run([CLOSURE] + args + ['--out', out], capture_output=True, text=True, cwd=TOP)
    rep = os.path.join(out, 'closure_report.json')
    return r, (json.load(open(rep)) if os.path.exists(rep) else None)


def main():
    global CLOSURE
    CLOSURE = arguments(__doc__, ('closure', {'help': 'the dspile-closure executable'})).closure
    tmp = tempfile.mkdtemp(prefix='closure_fake_')
    os.environ['FAKE_LMP_COUNTER'] = os.path.join(tmp, 'fake_lmp_runs.log')
    cfg = os.path.join(HERE, 'fake_triaxial.cfg')
    cache = os.path.join(tmp, 'cache')
    base = ['validate', '--setup', cfg, '--cache', cache, '--grid', '0.25'] + SMALL
    for effect, strength, seed in (('shape_rolling', '0.2', '10061'), ('contact_stiffness', '0.5', '10069')):
        r, rep = tool(base + ['--effect', effect, '--strength', strength, '--seed', seed, '--noise-seed', '5'],
                      os.path.join(tmp, effect))
        v = rep and rep['validation']
        check('undeclared %s = %s found' % (effect, strength), r.returncode == 0 and v and v['passed'],
              rep and 'named %s, strength %s, chi2 %.3g -> %.3g' % (rep['effect_added'], rep['strength_fitted'],
                                                                     rep['chi2_before'], rep['chi2_after']) or r.stderr[-500:],
              show=True)
    # the guard of a strength against packing scatter: the Student-t quantile of K - 1 degrees of freedom at the
    # normal z = 2's two-sided confidence (s_pack is estimated from the K packings); the tool's series is within
    # 1 % of it for 3 or more degrees of freedom
    rep = json.load(open(os.path.join(tmp, 'shape_rolling', 'closure_report.json')))
    K = len(SMALL[-1].split('=')[1].split())
    t_ref = student_t_quantile(2.0, K - 1)
    check('strength guard: the Student-t quantile of K-1 = %d degrees of freedom (%.4f by integration)' % (K - 1, t_ref),
          rep.get('strength_guard_factor') is not None and abs(rep['strength_guard_factor'] / t_ref - 1) < 0.01,
          'tool %s' % rep.get('strength_guard_factor'), show=True)
    r, rep = tool(base + ['--effect', 'none', '--seed', '10079'], os.path.join(tmp, 'none'))
    check('control gets no effect', r.returncode == 0 and rep and rep['validation']['passed'],
          rep and 'verdict %s, chi2 %.3g, noise level %.3g' % (rep['verdict'], rep['chi2_before'],
                                                              rep['noise_limit_chi2']) or r.stderr[-500:], show=True)
    # the set-up was given by its absolute path and lies inside the working directory (the repository top): the
    # report names it, the data, the inputs and the program relative to it; the repository's folder is nowhere in it
    md = open(os.path.join(tmp, 'none', 'closure_report.md')).read() if rep else ''
    program = os.path.relpath(CLOSURE, TOP) if CLOSURE.startswith(TOP + os.sep) else 'build/closure/dspile-closure'
    check('report paths relative to the working directory (set-up, data, inputs, program); the repository folder '
          'not named', rep and rep['setup_file'] == 'tests/closure/fake_triaxial.cfg' and
          rep['params']['input'] == 'inputs/in.triaxial' and rep['command'].startswith(program + ' validate ') and
          ' --setup tests/closure/fake_triaxial.cfg ' in rep['command'] and
          TOP + os.sep not in json.dumps(rep) and TOP + os.sep not in md,
          rep and 'setup_file %s, input %s, command %s' % (rep['setup_file'], rep['params']['input'],
                                                           rep['command'][:70]) or r.stderr[-500:], show=True)
    r, rep = tool(base + ['--effect', 'hidden:eff_xkratio', '--strength', '0.6', '--seed', '10091'],
                  os.path.join(tmp, 'hidden'))
    check('out-of-catalog effect ends unexplained', r.returncode == 0 and rep and rep['validation']['passed'],
          rep and 'verdict %s, best %s' % (rep['verdict'], rep['candidates'][0]['name']) or r.stderr[-500:], show=True)
    v = rep and rep['validation']
    check('out-of-catalog effect kn/ks x1.6: detectable at this size (counted)',
          v and v['detectable'] is True and v['chi2_hidden_change'] > v['detectable_limit_chi2'] and
          [c['passed'] for c in v['checks']] == [True],
          v and 'hidden change chi2 %.4g, detectable size %.4g' % (v['chi2_hidden_change'], v['detectable_limit_chi2'])
          or '', show=True)
    # a residual within noise gets no effect, even where a candidate would lower the criterion: packing 10141 with
    # a small out-of-catalog change (kn/ks x 1.03) is within noise; the code before issue 14 added loading_rate there
    r, rep = tool(base + ['--effect', 'hidden:eff_xkratio', '--strength', '0.03', '--seed', '10141'],
                  os.path.join(tmp, 'within_noise'))
    check('a residual within noise (where a candidate lowers the criterion) gets no effect',
          rep and rep['chi2_before'] <= rep['noise_limit_chi2'] and min(c['delta_BIC'] for c in rep['candidates']) < 0
          and rep['effect_added'] == '' and rep['verdict'] == 'no_effect_needed',
          rep and 'chi2 %.4g, noise level %.4g, best dBIC %.3g (%s), added %r, verdict %s' % (
              rep['chi2_before'], rep['noise_limit_chi2'], rep['candidates'][0]['delta_BIC'],
              rep['candidates'][0]['name'], rep['effect_added'], rep['verdict']) or r.stderr[-500:], show=True)
    # that hidden change is smaller than what the packing scatter and the data's uncertainty let through: reported
    # as not detectable, neither pass nor failure (the code before issue 14 counted it as a failed validation)
    v = rep and rep['validation']
    check('hidden kn/ks x1.03 (change below the detectable size): reported not detectable, not counted',
          r.returncode == 0 and v and v['passed'] and v['detectable'] is False and
          v['chi2_hidden_change'] <= v['detectable_limit_chi2'] and
          [(c['passed'], c.get('status')) for c in v['checks']] == [(None, 'not_detectable')] and
          'NOT DETECTABLE' in open(os.path.join(tmp, 'within_noise', 'closure_report.md')).read(),
          v and 'hidden change chi2 %.4g, detectable size %.4g, exit %d' % (
              v['chi2_hidden_change'], v['detectable_limit_chi2'], r.returncode) or r.stderr[-500:], show=True)
    # two catalog effects at once (shape 0.1 and stiffness 1.0 on packing 10069): with search.max_effects 2 the pair
    # is named and both strengths recovered; with one effect (the default) the same data end partly explained
    pair = base + ['--effect', 'shape_rolling,contact_stiffness', '--strength', '0.1,1.0', '--seed', '10069',
                   '--noise-seed', '5']
    r, rep = tool(pair + ['--set', 'search.max_effects=2'], os.path.join(tmp, 'pair'))
    v = rep and rep['validation']
    check('two effects at once (shape 0.1, stiffness 1.0) recovered as that pair with max_effects 2',
          r.returncode == 0 and v and v['passed'] and
          sorted(e['name'] for e in rep['effects_added']) == ['contact_stiffness', 'shape_rolling'],
          rep and 'added %s, chi2 %.4g -> single %.4g -> pair %.4g' % (
              ', '.join('%s %.4g' % (e['name'], e['strength']) for e in rep['effects_added']), rep['chi2_before'],
              rep['chi2_single_effect'], rep['chi2_after']) or r.stderr[-500:], show=True)
    # the second effect passed the single effect's guard: its linearised joint strength (the pair fit's first
    # point) above the same Student-t factor times its packing-equivalent strength and standard error
    second = rep and rep['pair_tried'] and [c for c in rep['candidates'] if c['name'] == rep['pair_tried']][0]
    check('pair: the second effect passed the single effect\'s Student-t guard (%.4f)' % t_ref,
          second and rep.get('strength_guard_factor') is not None and
          abs(rep['strength_guard_factor'] / t_ref - 1) < 0.01 and
          abs(rep['pair_points'][0]['strength_2']) > rep['strength_guard_factor'] * max(
              second['strength_packing_equivalent'], second['strength_std_error']),
          second and '%s %.4g > %s x max(%.4g, %.4g)' % (
              second['name'], rep['pair_points'][0]['strength_2'], rep.get('strength_guard_factor'),
              second['strength_packing_equivalent'], second['strength_std_error']) or r.stderr[-500:], show=True)
    r, rep = tool(pair, os.path.join(tmp, 'pair_single'))
    check('the same data with one effect only: one effect added, the rest unexplained',
          rep and len(rep['effects_added']) == 1 and rep['verdict'] == 'partly_explained' and rep['pair_points'] == [],
          rep and 'added %s, verdict %s, chi2 %.4g' % (rep['effect_added'], rep['verdict'], rep['chi2_after'])
          or r.stderr[-500:], show=True)
    check('figure written', os.path.getsize(os.path.join(tmp, 'hidden', 'closure.png')) > 10000)

    # a hidden variable that acts while the packing is made (the preparation friction) must reach the truth run's
    # own preparation: fake_lmp makes porosity 0.386 + 0.3 (fric_prep - 0.1), denser is stronger
    # fake_triaxial.cfg with a preparation stage, as closure/setups/triaxial.cfg has, and the preparation friction
    # taken out of the parameters, so that the validation can hide it
    prep_cfg = os.path.join(tmp, 'fake_triaxial_prep.cfg')
    text = open(cfg).read().replace(' -var fric_prep ${fric_prep}', '').replace('\nfric_prep = 0.30\n', '\n')
    text = text.replace('= ../../', '= ' + TOP + '/').replace('lmp = fake_lmp.py', 'lmp = ' + os.path.join(HERE, 'fake_lmp.py'))
    text = text.replace('[params]', 'prepare_overrides = eps_end=0.0001\nprepare_output = packing.data\n'
                        'prepare_pass = prepare=read packing=${prepared}\n\n[params]', 1)
    open(prep_cfg, 'w').write(text)
    r, rep = tool(['validate', '--setup', prep_cfg, '--cache', cache, '--grid', '0.25'] + SMALL +
                  ['--effect', 'hidden:fric_prep', '--strength', '0.03', '--seed', '10093'], os.path.join(tmp, 'prep'))
    v = rep and rep['validation']
    check('hidden preparation friction: the truth run was prepared with it (porosity 0.365), the baseline without '
          '(0.386), both in the report', v and abs(v['truth_porosity'] - 0.365) < 1e-6 and
          abs(v['baseline_porosity'] - 0.386) < 1e-6,
          v and f"truth {v['truth_porosity']}, baseline {v['baseline_porosity']}" or r.stderr[-500:], show=True)
    check('hidden preparation friction: the data carry the density difference (not "no effect needed")',
          rep and rep['verdict'] != 'no_effect_needed' and rep['chi2_before'] > rep['noise_limit_chi2'],
          rep and f"verdict {rep['verdict']}, chi2 {rep['chi2_before']:.3g}, noise level {rep['noise_limit_chi2']:.3g}"
          or r.stderr[-500:], show=True)

    # the initial density as a catalog effect acting in the preparation (stage = preparation): its section taken
    # from closure/setups/triaxial.cfg; a density difference hidden in the data (strength -0.07: porosity
    # 0.386 - 0.3 x 0.07 = 0.365 in fake_lmp) must be named and its strength recovered within 25 %
    real_cfg = open(os.path.join(TOP, 'closure', 'setups', 'triaxial.cfg')).read()
    dens_section = real_cfg[real_cfg.index('[effect initial_density]'):real_cfg.index('[search]')]
    dens_cfg = os.path.join(tmp, 'fake_triaxial_dens.cfg')
    open(dens_cfg, 'w').write(text.replace('[search]', dens_section + '[search]'))
    r, rep = tool(['validate', '--setup', dens_cfg, '--cache', cache, '--grid', '0.25'] + SMALL +
                  ['--effect', 'initial_density', '--strength', '-0.07', '--seed', '10093'], os.path.join(tmp, 'dens'))
    v = rep and rep['validation']
    check('hidden density difference (eff_dens -0.07) recovered by the preparation-stage density effect',
          r.returncode == 0 and v and v['passed'] and rep['effect_added'] == 'initial_density',
          rep and 'named %s, strength %s, chi2 %.3g -> %.3g' % (rep['effect_added'], rep['strength_fitted'],
                                                              rep['chi2_before'], rep['chi2_after']) or r.stderr[-500:],
          show=True)
    check('density effect: the report states the truth run\'s porosity (0.365) and the baseline\'s (0.386)',
          v and abs(v['truth_porosity'] - 0.365) < 1e-6 and abs(v['baseline_porosity'] - 0.386) < 1e-6,
          v and f"truth {v['truth_porosity']}, baseline {v['baseline_porosity']}" or '', show=True)

    check('density effect: a fit inside the expected range of triaxial.cfg gets no warning',
          rep and rep['warnings'] == [], rep and 'warnings %s' % rep['warnings'] or '', show=True)
    # the same analysis (all runs from the cache) with a deliberately set expected range that excludes the truth
    import re
    out_cfg = os.path.join(tmp, 'fake_triaxial_dens_expected.cfg')
    section = re.sub(r'expected_min = .*', 'expected_min = 0.0', dens_section)
    section = re.sub(r'expected_max = .*', 'expected_max = 0.05', section)
    section = re.sub(r'expected_source = .*', 'expected_source = a range set to exclude the truth (test)', section)
    open(out_cfg, 'w').write(text.replace('[search]', section + '[search]'))
    r, rep = tool(['validate', '--setup', out_cfg, '--cache', cache, '--grid', '0.25'] + SMALL +
                  ['--effect', 'initial_density', '--strength', '-0.07', '--seed', '10093'], os.path.join(tmp, 'dens_w'))
    w = rep and rep['warnings']
    md = os.path.exists(os.path.join(tmp, 'dens_w', 'closure_report.md')) and \
        open(os.path.join(tmp, 'dens_w', 'closure_report.md')).read() or ''
    check('density effect: a fit outside a deliberately set expected range [0, 0.05] is warned of (JSON and markdown, '
          'both numbers and the reason)',
          w and len(w) == 1 and w[0]['effect'] == 'initial_density' and w[0]['expected_min'] == 0.0 and
          w[0]['expected_max'] == 0.05 and abs(w[0]['strength'] - rep['strength_fitted']) < 1e-9 and
          'below the expected range [0, 0.05]' in w[0]['text'] and 'exclude the truth' in w[0]['text'] and
          '**Warning:** ' + w[0]['text'] in md,
          w and w[0]['text'] or (r.stderr[-500:] if r else ''), show=True)

    # predict: the fitted model of a report folder at another confining stress, against fake_lmp's closed form
    from fake_lmp import curve, packing_scatter
    import csv as csvmod

    def predict(args, out):
        r = subprocess.run([CLOSURE, 'predict'] + args + ['--out', out, '--cache', cache] + SMALL,
                           capture_output=True, text=True, cwd=TOP)
        pj = os.path.join(out, 'prediction.json')
        if r.returncode or not os.path.exists(pj):
            return r, None, None
        rows = [row for row in csvmod.DictReader(l for l in open(os.path.join(out, 'prediction.csv'))
                                                 if not l.startswith('#'))]
        return r, json.load(open(pj)), rows

    seeds = [int(x) for x in SMALL[-1].split('=')[1].split()]

    def against(rows, v):
        # the prediction is the mean (and sample standard deviation) over the set-up's packings: the closed form
        # averaged over the same packings' scatter (fake_lmp.packing_scatter) is its exact truth, to the 6 digits
        # fake_lmp writes. (The closed form of the zero-scatter packing is not: fake_lmp's dilatancy scatter is
        # 0.93 +- 0.16 on these six seeds, not 0 +- 1, and that curve lies 0.4 % off in eps_v at 10 %.) Also the
        # closed form at the set-ups' 50 kPa, to show that the override acted.
        per_seed = [curve(v, packing_scatter(sd)) for sd in seeds]
        at50 = [curve(dict(v, p_conf=50000.0), packing_scatter(sd)) for sd in seeds]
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

    fitted = json.load(open(os.path.join(tmp, 'shape_rolling', 'closure_report.json')))['strengths_after']
    r, pj, rows = predict(['--setup', cfg, '--report', os.path.join(tmp, 'shape_rolling'), '--set', 'p_conf=98000'],
                          os.path.join(tmp, 'pred'))
    ok = pj and against(rows, dict(fitted, p_conf=98000.0, eps_end=0.10))
    check('predict: the fitted model (shape %.4g) at p_conf 98 kPa: mean and std over the packings are the closed '
          'form\'s, the 50 kPa curve is not' % fitted.get('eff_shape', float('nan')),
          ok and ok[0] and ok[1] <= 1.0 and ok[2] > 1.0 and pj['strengths'] == fitted and
          pj['overrides'].get('p_conf') == '98000' and pj['model'] == 'fitted',
          ok and 'worst deviation %.3g of the allowed 2e-5 (relative), 50 kPa curve at the end %.3g of it; strengths %s' % (
              ok[1], ok[2], pj['strengths'])
          or r.stderr[-500:], show=True)
    r, pj, rows = predict(['--setup', cfg, '--baseline', '--set', 'p_conf=98000'], os.path.join(tmp, 'pred_base'))
    ok = pj and against(rows, {'p_conf': 98000.0, 'eps_end': 0.10})
    check('predict --baseline: the Table 1 model at 98 kPa is the closed form without effects',
          ok and ok[0] and ok[1] <= 1.0 and pj['strengths'] == {} and pj['model'] == 'baseline',
          ok and 'worst deviation %.3g of the allowed' % ok[1] or r.stderr[-500:], show=True)
    base_rows = rows
    r, pj, rows = predict(['--setup', cfg, '--report', os.path.join(tmp, 'none'), '--set', 'p_conf=98000'],
                          os.path.join(tmp, 'pred_none'))
    check('predict from a report without a fit: the baseline prediction', pj and pj['strengths'] == {} and rows == base_rows,
          pj and 'strengths %s, same rows as --baseline: %s' % (pj['strengths'], rows == base_rows) or r.stderr[-500:],
          show=True)
    # a preparation-stage fit: each packing's porosity in prediction.json; and the data file is never read
    nodata_cfg = os.path.join(tmp, 'fake_triaxial_dens_nodata.cfg')
    open(nodata_cfg, 'w').write(open(dens_cfg).read().replace('data = ' + TOP + '/data/', 'data = /nonexistent/'))
    r, pj, rows = predict(['--setup', nodata_cfg, '--report', os.path.join(tmp, 'dens')], os.path.join(tmp, 'pred_dens'))
    s_dens = json.load(open(os.path.join(tmp, 'dens', 'closure_report.json')))['strengths_after'].get('eff_dens', 0.0)
    check('predict: the density fit (eff_dens %.4g) gives each packing porosity 0.386 + 0.3 eff_dens; the set-up\'s '
          'data file (absent) is not read' % s_dens,
          pj and len(pj['porosity']) == K and all(abs(p - (0.386 + 0.3 * s_dens)) < 2e-6 for p in pj['porosity'].values()),
          pj and 'porosity %s' % pj['porosity'] or r.stderr[-500:], show=True)
    for name, args, want in (
            ('neither --report nor --baseline', ['--setup', cfg], 'exactly one of --report DIR'),
            ('both --report and --baseline', ['--setup', cfg, '--baseline', '--report', tmp], 'exactly one of --report DIR'),
            ('a report folder without closure_report.json', ['--setup', cfg, '--report', tmp], 'closure_report.json'),
            ('an unknown --set key', ['--setup', cfg, '--baseline', '--set', 'p_cnof=98000'], "'p_cnof' is not a [params] key"),
            ('a fitted effect the set-up does not have', ['--setup', cfg, '--report', os.path.join(tmp, 'dens')],
             'strengths_after.eff_dens is not an effect variable')):
        r, pj, rows = predict(args, os.path.join(tmp, 'pred_bad'))
        check('predict, bad arguments (%s): a clear error' % name,
              r.returncode == 1 and pj is None and 'ERROR' in r.stderr and want in r.stderr,
              r.stderr.strip().splitlines()[0] if r.stderr.strip() else 'exit %d' % r.returncode, show=True)

    # cache keys: only the variables that change the physics. The analyses above ran the baseline and the shape
    # probe (0.1) on the six packings with the full catalog (every other effect variable given as 0); a restricted
    # catalog, or a strength given as 0, must reuse those runs, and fake_lmp must not be started at all
    def fitted_report(name, strengths):
        folder = os.path.join(tmp, name)
        os.makedirs(folder, exist_ok=True)
        json.dump({'strengths_after': strengths}, open(os.path.join(folder, 'closure_report.json'), 'w'))
        return folder
    for name, args, want_runs in (
            ('baseline, catalog restricted to shape_rolling', ['--baseline', '--set', 'effects=shape_rolling'], 0),
            ('shape 0.1, catalog restricted to shape and stiffness',
             ['--report', fitted_report('rep_shape', {'eff_shape': 0.1}),
              '--set', 'effects=shape_rolling,contact_stiffness'], 0),
            ('shape 0.1 with stiffness given as 0',
             ['--report', fitted_report('rep_shape_stiff0', {'eff_shape': 0.1, 'eff_stiff': 0.0})], 0),
            ('shape 0.100001 (a changed strength)',
             ['--report', fitted_report('rep_shape_changed', {'eff_shape': 0.100001})], K),
            ('the baseline at p_conf 50001 Pa (a changed parameter)', ['--baseline', '--set', 'p_conf=50001'], K)):
        n0 = runs_made()
        r, pj, rows = predict(['--setup', cfg] + args, os.path.join(tmp, 'pred_key'))
        made = runs_made() - n0
        check('cache key: %s: %d model runs made (%s)' % (name, want_runs, 'all reused' if want_runs == 0 else 'rerun'),
              pj and made == want_runs and pj['runs_done'] == want_runs and pj['runs_reused'] == K - want_runs,
              pj and 'fake_lmp started %d times; done %d reused %d' % (made, pj['runs_done'], pj['runs_reused'])
              or r.stderr[-500:], show=True)

    # cache: the same analysis again runs nothing
    r, rep = tool(base + ['--effect', 'none', '--seed', '10079'], os.path.join(tmp, 'none_again'))
    check('repeated analysis reuses every run', rep and rep['runs_done'] == 0 and rep['runs_reused'] > 0,
          rep and 'done %d reused %d' % (rep['runs_done'], rep['runs_reused']) or r.stderr[-500:], show=True)

    # cache invalidation: a private copy of the inputs and the model; change an include, then the "binary"
    priv = os.path.join(tmp, 'priv')
    shutil.copytree(os.path.join(TOP, 'inputs'), os.path.join(priv, 'inputs'))
    shutil.copy(os.path.join(HERE, 'fake_lmp.py'), os.path.join(priv, 'fake_lmp.py'))
    text = open(cfg).read().replace('= ../../inputs', '= ./inputs')
    text = text.replace('data = ../../data', 'data = ' + os.path.join(TOP, 'data'))
    text = text.replace('plot_script = ../../closure', 'plot_script = ' + os.path.join(TOP, 'closure'))
    open(os.path.join(priv, 'setup.cfg'), 'w').write(text)
    run = ['run', '--setup', os.path.join(priv, 'setup.cfg'), '--cache', os.path.join(priv, 'cache'),
           '--set', 'effects=shape_rolling'] + SMALL
    r, first = tool(run, os.path.join(priv, 'o1'))
    with open(os.path.join(priv, 'inputs', 'include', 'material_rrlinear.in'), 'a') as f:
        f.write('# a changed include\n')
    r, second = tool(run, os.path.join(priv, 'o2'))
    check('changed include file: nothing reused', second and second['runs_done'] == first['runs_done'],
          second and 'done %d reused %d (first analysis: done %d)' % (second['runs_done'], second['runs_reused'], first['runs_done'])
          or r.stderr[-500:], show=True)
    with open(os.path.join(priv, 'fake_lmp.py'), 'a') as f:
        f.write('# another build of the model binary\n')
    r, third = tool(run, os.path.join(priv, 'o3'))
    check('changed model binary: nothing reused', third and third['runs_done'] == first['runs_done'],
          third and 'done %d reused %d' % (third['runs_done'], third['runs_reused']) or r.stderr[-500:], show=True)
    shutil.rmtree(tmp, ignore_errors=True)
    return exit_code()


if __name__ == '__main__':
    sys.exit(main())
