#!/usr/bin/env python3
"""A stand-in for lmp in the closure tool's own tests: takes lmp's command line (-in FILE -var NAME VALUE ...),
writes ${out}/triaxial.csv with the columns of inputs/in.triaxial from a closed-form curve whose effect signatures
are known exactly (linear in each strength), plus a smooth packing-to-packing scatter chosen by the seed.
It tests the tool's logic (alignment, noise model, signatures, ranking, fit), not the physics."""
import math
import random
import sys

args = sys.argv[1:]
v = {}
i = 0
while i < len(args):
    if args[i] == '-var':
        v[args[i + 1]] = args[i + 2]
        i += 3
    else:
        i += 2 if args[i] in ('-in', '-log', '-screen') else 1
g = lambda k, d=0.0: float(v.get(k, d))
if 'out' not in v:
    sys.exit('fake_lmp: ERROR: -var out missing')
rng = random.Random(int(v.get('seed', '1')))
a_pk, a_dil, a_ep = rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)   # packing scatter
shape, rough, stiff, rate, xk = (g('eff_shape'), g('eff_rough'), g('eff_stiff'), g('eff_rate'), g('eff_xkratio'))
# The preparation (set-ups with prepare_output: run_fake_checks.py makes one): every run writes ${out}/packing.data with
# the porosity its preparation friction gives (0.386 at the default 0.1, looser with more friction); a run given
# `prepare read` takes the porosity of its packing, and a denser packing is stronger. Without `prepare` (the other
# set-ups) the curves are as before and the porosity column reads 0.4. The density effect eff_dens (added preparation
# friction, inputs/effects/triaxial_prepare.in) acts here only: on the packing made.
porosity_made = 0.386 + 0.3 * (g('fric_prep', 0.1) + g('eff_dens') - 0.1)
with open(v['out'] + '/packing.data', 'w') as f:
    f.write(f'porosity {porosity_made:.6g}\n')
porosity = 0.4
dense = 0.0
if v.get('prepare') == 'read':
    porosity = float(open(v['packing']).read().split()[1])
    dense = 0.386 - porosity
r_peak = 4.6 + 0.12 * a_pk + 6.0 * shape + 3.0 * rough + 0.2 * rate + 60.0 * dense
r_res = 3.2 + 0.08 * a_pk + 8.0 * shape + 1.0 * rough + 0.1 * rate
eps_p = 3.0 + 0.15 * a_ep - 2.0 * stiff + 0.5 * rough
dil = 1.0 + 0.05 * a_dil + 2.0 * shape + 0.5 * rough - 0.3 * rate
eps_end = 100.0 * g('eps_end', 0.1)
with open(v['out'] + '/triaxial.csv', 'w') as f:
    f.write('step,eps_a_pct,sigma1_kPa,sigma3_kPa,stress_ratio,phi_mob_deg,eps_v_pct,porosity,coordination\n')
    n = 200
    for k in range(n + 1):
        e = eps_end * k / n
        t = e / eps_p
        rise = 1.0 - math.exp(-3.0 * t)
        soft = math.exp(-max(0.0, e - eps_p) / (3.0 + 10 * xk))
        r = 1.0 + (r_peak - 1.0) * rise * soft + (r_res - 1.0) * rise * (1.0 - soft)
        ev = 0.3 * e * math.exp(-2.0 * t) - dil * max(0.0, e - 0.4 * eps_p) * (1.0 - 0.5 * xk)
        phi = math.degrees(math.asin((r - 1.0) / (r + 1.0)))
        f.write(f'{k},{e:.6g},{50*r:.6g},50,{r:.6g},{phi:.6g},{ev:.6g},{porosity:.6g},4.5\n')
print('fake_lmp done')
