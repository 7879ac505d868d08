#!/usr/bin/env python3
"""Table of dspile-closure validation reports: every OUT_DIR/*/closure_report.json with a "validation" entry.

usage: validation_table.py OUT_DIR   (Markdown on stdout)
"""
import argparse
import glob
import json
import os


def main(out):
    rows = []
    for p in sorted(glob.glob(os.path.join(out, '*', 'closure_report.json'))):
        r = json.load(open(p))
        v = r.get('validation')
        if not v:
            continue
        cand = {c['name']: c for c in r['candidates']}
        t = v['truth_effect']
        pack = cand[t]['strength_packing_equivalent'] if t in cand else None
        rows.append((os.path.basename(os.path.dirname(p)), t, v['truth_strength'], v['seed'], r['verdict'],
                     r['effect_added'] or '-', r['strength_fitted'], v['strength_rel_error'], pack,
                     r['chi2_before'], r['chi2_after'], r['noise_limit_chi2'],
                     ', '.join('%s %s' % (c['check'], 'ok' if c['passed'] else 'FAIL') for c in v['checks']),
                     r['runs_done'], r['wall_seconds'], r['params'].get('N'), r['params'].get('eps_end')))
    f = lambda x, fmt='%.3g': '-' if x is None else (fmt % x if isinstance(x, (int, float)) else str(x))
    print('| case | truth | truth strength | unseen packing | verdict | effect named | fitted strength | strength'
          ' error | packing-equivalent strength | chi2 before | chi2 after | noise level | checks | new runs |'
          ' wall s | N | eps_end |')
    print('|' + '---|' * 17)
    for row in rows:
        print('| ' + ' | '.join([row[0], row[1], f(row[2]), str(row[3]), row[4], row[5], f(row[6]),
                                 f(row[7] * 100 if row[7] is not None else None, '%.0f %%'), f(row[8]), f(row[9]),
                                 f(row[10]), f(row[11]), row[12], str(row[13]), f(row[14], '%.0f'), str(row[15]),
                                 str(row[16])]) + ' |')


if __name__ == '__main__':
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('out_dir')
    main(ap.parse_args().out_dir)
