#!/usr/bin/env python3
"""A stand-in for lmp in the closure tool's own tests: takes lmp's command line (-in FILE -var NAME VALUE ...),
writes ${out}/triaxial.csv with the columns of inputs/in.triaxial from a closed-form curve whose effect signatures
are known exactly (linear in each strength), plus a smooth packing-to-packing scatter chosen by the seed.
It tests the tool's logic (alignment, noise model, signatures, ranking, fit), not the physics. With the environment
variable FAKE_LMP_COUNTER set, every run appends a line to that file (the tests count the runs really made).
`curve` is the closed form itself: the tests compare the tool's predictions with it (run_fake_checks.py)."""
import argparse
import math
import os
import random
import re
import sys


def packing_scatter(seed):
    """the packing's deviations (peak, dilatancy, strain at peak), standard normal, chosen by the seed"""
    rng = random.Random(int(seed))
    return rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)


def curve(v, scatter=(0.0, 0.0, 0.0), dense=0.0, n=200):
    """rows (eps_a_pct, stress_ratio, eps_v_pct) of the model with variables v (name -> value) on a packing with
    the given scatter (0: the mean packing) and density offset dense = 0.386 - porosity"""
    g = lambda k, d=0.0: float(v.get(k, d))
    a_pk, a_dil, a_ep = scatter
    shape, rough, stiff, rate, xk = (g('eff_shape'), g('eff_rough'), g('eff_stiff'), g('eff_rate'), g('eff_xkratio'))
    # a higher confining stress lowers the peak and the dilatancy of a dense sand (Bolton 1986, Geotechnique
    # 36(1):65-78: the dilatancy index falls with ln p'); none at the set-ups' 50 kPa
    lp = math.log(g('p_conf', 50000.0) / 50000.0)
    r_peak = 4.6 + 0.12 * a_pk + 6.0 * shape + 3.0 * rough + 0.2 * rate + 60.0 * dense - 0.5 * lp
    r_res = 3.2 + 0.08 * a_pk + 8.0 * shape + 1.0 * rough + 0.1 * rate
    eps_p = 3.0 + 0.15 * a_ep - 2.0 * stiff + 0.5 * rough
    dil = 1.0 + 0.05 * a_dil + 2.0 * shape + 0.5 * rough - 0.3 * rate - 0.2 * lp
    eps_end = 100.0 * g('eps_end', 0.1)
    rows = []
    for k in range(n + 1):
        e = eps_end * k / n
        t = e / eps_p
        rise = 1.0 - math.exp(-3.0 * t)
        soft = math.exp(-max(0.0, e - eps_p) / (3.0 + 10 * xk))
        r = 1.0 + (r_peak - 1.0) * rise * soft + (r_res - 1.0) * rise * (1.0 - soft)
        ev = 0.3 * e * math.exp(-2.0 * t) - dil * max(0.0, e - 0.4 * eps_p) * (1.0 - 0.5 * xk)
        rows.append((e, r, ev))
    return rows


def porosity_made(v):
    """The preparation: the porosity its friction gives (0.386 at the default 0.1, looser with more friction); the
    density effect eff_dens (added preparation friction, inputs/effects/triaxial_prepare.in) acts here only"""
    return 0.386 + 0.3 * (float(v.get('fric_prep', 0.1)) + float(v.get('eff_dens', 0.0)) - 0.1)


def command_line(args):
    """lmp's command line as far as the stand-in reads it: the -var pairs as a dict; -in, -log, -screen and any
    other word (lmp's other switches) are accepted and not used"""
    ap = argparse.ArgumentParser(prog='fake_lmp.py', description=__doc__, allow_abbrev=False)
    # a value such as -1e-05 is a value, not a switch: argparse's own test takes only -1 and -0.5 for numbers
    ap._negative_number_matcher = re.compile(r'^-\.?\d')
    ap.add_argument('-in', dest='input', help='the input file (not read: the curve is closed-form)')
    ap.add_argument('-log', help='log file (none written)')
    ap.add_argument('-screen', help='screen file (none written)')
    ap.add_argument('-var', nargs=2, action='append', default=[], metavar=('NAME', 'VALUE'),
                    help='an index variable of the input')
    a, _ = ap.parse_known_args(args)
    return dict(a.var)


def main(args):
    v = command_line(args)
    if 'out' not in v:
        sys.exit('fake_lmp: ERROR: -var out missing')
    # the tests count the model runs the tool really starts (cache reuse): one line per run, its variables
    if os.environ.get('FAKE_LMP_COUNTER'):
        with open(os.environ['FAKE_LMP_COUNTER'], 'a') as f:
            f.write(' '.join('%s=%s' % kv for kv in sorted(v.items()) if kv[0] != 'out') + '\n')
    # Every run writes ${out}/packing.data with the porosity its preparation gives; a run given `prepare read` (set-ups
    # with prepare_output: run_fake_checks.py makes one) takes the porosity of its packing, and a denser packing is
    # stronger. Without `prepare` (the other set-ups) the curves are as before and the porosity column reads 0.4.
    with open(v['out'] + '/packing.data', 'w') as f:
        f.write(f'porosity {porosity_made(v):.6g}\n')
    porosity = 0.4
    dense = 0.0
    if v.get('prepare') == 'read':
        porosity = float(open(v['packing']).read().split()[1])
        dense = 0.386 - porosity
    sigma3 = float(v.get('p_conf', 50000.0)) / 1000.0
    with open(v['out'] + '/triaxial.csv', 'w') as f:
        f.write('step,eps_a_pct,sigma1_kPa,sigma3_kPa,stress_ratio,phi_mob_deg,eps_v_pct,porosity,coordination\n')
        for k, (e, r, ev) in enumerate(curve(v, packing_scatter(v.get('seed', '1')), dense)):
            phi = math.degrees(math.asin((r - 1.0) / (r + 1.0)))
            f.write(f'{k},{e:.6g},{sigma3*r:.6g},{sigma3:.6g},{r:.6g},{phi:.6g},{ev:.6g},{porosity:.6g},4.5\n')
    print('fake_lmp done')


if __name__ == '__main__':
    main(sys.argv[1:])
