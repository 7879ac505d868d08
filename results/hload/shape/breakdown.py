"""The sand's X force balance at 1, 2, 4, 6, 10, 15 mm of head displacement from in.hload runs' load_displacement.csv
(markdown). The residual is the sum of the sand's forces on the bodies less the damping force: the sand's inertia.
Runs from before the damping column print nan for it.
usage: breakdown.py OUT [OUT ...]"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
from summarize import at, table  # noqa: E402  (results/hload/summarize.py: the CSV reader and the interpolation)

BODIES = ('sand_on_y_walls_x_N', 'sand_on_top_x_N', 'sand_on_base_x_N', 'damping_on_sand_x_N')

for out in sys.argv[1:]:
    t = table(os.path.join(out, 'load_displacement.csv'))
    print(f'{out}:')
    print('| d [mm] | load | sand on plates (net) | Y walls | top | base | damping | residual |')
    print('|---|---|---|---|---|---|---|---|')
    for d in (1, 2, 4, 6, 10, 15):
        g = lambda k: at(t, k, d) if k in t else float('nan')
        plates = g('sand_on_left_plate_x_N') + g('sand_on_right_plate_x_N')
        yw, top, base, damp = (g(k) for k in BODIES)
        print(f'| {d:.1f} | {g("load_N"):.1f} | {plates:.1f} | {yw:.1f} | {top:.1f} | {base:.1f} | {damp:.1f} | '
              f'{plates + yw + top + base - damp:.1f} |')
