#!/usr/bin/env python3
"""The plates' own share of the horizontal load: the two plates of a coupled run without the sand.

Takes the shellfe input a coupled run of inputs/in.hload wrote (OUT/plates.in), keeps the plates, supports, head
condition and ties, drops the sand's side (partner commands, the air pressure that only acts where sand is behind
the plate, the VTK output), prescribes the loaded head's ux up to the run's final head displacement in load steps,
runs shellfe standalone and writes OUT/plates_alone.csv: head_disp_mm, plates_alone_N (the head reaction in X of
both heads, as in.hload's load). Nonlinear like the coupled run, so the difference to the coupled load is what the
sand carries. With a loading-frame spring of stiffness K on the head (in.hload's eff_frame: `spring HEAD ux K
rigid`), head_disp_mm is the actuator's travel as in the coupled run: the head is prescribed at u and the
actuator behind the spring stands at u + F / K (statics of the series spring; the spring itself is dropped).
With `head particles` (doc/hload_heads.md: no head driven in the FE, a gauge spring on each head) both heads are
prescribed in ux and free to turn: the two plates as cantilevers pushed at their heads.

usage: plates_alone.py OUT SHELLFE [steps (30)]
  the final head displacement is the last one of OUT/load_displacement.csv
"""
import argparse
import csv
import os
import re
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('out', help='the output folder of a coupled in.hload run')
    ap.add_argument('shellfe', help='the shellfe executable')
    ap.add_argument('steps', type=int, nargs='?', default=30)
    a = ap.parse_args()
    out, shellfe, steps = a.out, a.shellfe, a.steps
    coupled = list(csv.DictReader(open(os.path.join(out, 'load_displacement.csv'))))
    d_end = 1e-3 * float(coupled[-1]['head_disp_mm'])
    src = open(os.path.join(out, 'plates.in')).read().splitlines()
    head = None
    for l in src:
        m = re.match(r'partner head (\S+) ux velocity', l)
        if m:
            head = m.group(1)
    # head particles (doc/hload_heads.md): no head is driven in the FE; each head carries a gauge spring in ux.
    # Without the sand the reference is both heads pushed in X by the coupled run's head displacement, free to turn.
    gauges = [l.split()[1] for l in src if re.fullmatch(r'spring \S+\.u1 ux \S+', l.strip())]
    if head is None and not gauges:
        sys.exit(f'{out}/plates.in: no "partner head SET ux velocity V" line and no head gauge springs: '
                 'not a coupled in.hload run')
    pushed = [head] if head is not None else gauges
    keep = []
    k_frame = None
    for l in src:
        w = l.split()
        if not w or w[0] in ('partner', 'pressure', 'elemset', 'output', 'analysis'):
            continue
        if head is not None and w[:3] == ['spring', head, 'ux']:
            k_frame = float(w[3])  # the frame: the head is prescribed below, the spring's stretch added after
            continue
        if head is None and w[0] == 'spring' and w[1] in gauges and w[2] == 'ux':
            continue  # a gauge spring (head particles): the head is prescribed below
        if w[0] == 'fix' and w[1] in pushed:
            continue  # re-written below with the head displacement
        keep.append(l)
    for h in pushed:
        head_fix = [l for l in src if l.split()[:2] == ['fix', h]]
        dofs = ' '.join(' '.join(l.split()[2:]) for l in head_fix)
        keep.append(f'fix {h} {dofs} ux {d_end!r}'.replace('  ', ' '))
    keep.append(f'analysis static nonlinear steps {steps}')
    keep.append(f'output {os.path.join(out, "plates_alone")} every 1')
    path = os.path.join(out, 'plates_alone.in')
    open(path, 'w').write('\n'.join(keep) + '\n')
    r = subprocess.run([shellfe, path], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f'plates_alone.py: shellfe failed on {path}:\n{r.stdout}{r.stderr}')
    rows = list(csv.DictReader(open(os.path.join(out, 'plates_alone_reactions.csv'))))
    heads = [k for k in rows[0] if k.endswith('.u1:Fx')]
    with open(os.path.join(out, 'plates_alone.csv'), 'w') as f:
        f.write('head_disp_mm,plates_alone_N\n')
        for q in rows:
            force = sum(float(q[k]) for k in heads)
            travel = d_end * float(q['time']) + (force / k_frame if k_frame else 0.0)
            f.write(f"{1000.0 * travel:.6g},{force:.10g}\n")
    last = rows[-1]
    print(f'plates alone: {sum(float(last[k]) for k in heads):.3f} N at {1000 * d_end:.2f} mm head displacement'
          f'{" (plus the frame spring stretch)" if k_frame else ""} ({path})')


if __name__ == '__main__':
    main()
