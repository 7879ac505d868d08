"""The sand's X force balance at 1, 2, 4, 6, 10, 15 mm of head displacement from in.hload runs' load_displacement.csv
(markdown). The residual is the sum of the sand's forces on the bodies less the damping force: the sand's inertia.
usage: breakdown.py OUT [OUT ...]"""
import csv, sys
def near(rows, d):
    return min(rows, key=lambda r: abs(float(r['head_disp_mm']) - d))
for out in sys.argv[1:]:
    rows = list(csv.DictReader(open(out + '/load_displacement.csv')))
    print(f'{out}:')
    print('| d [mm] | load | sand on plates (net) | Y walls | top | base | damping | residual |')
    print('|---|---|---|---|---|---|---|---|')
    for d in (1, 2, 4, 6, 10, 15):
        r = near(rows, d)
        g = lambda k: float(r[k]) if k in r and r[k] not in (None, '') else float('nan')
        pl = g('sand_on_left_plate_x_N') + g('sand_on_right_plate_x_N')
        yw, tp, bs, dm = g('sand_on_y_walls_x_N'), g('sand_on_top_x_N'), g('sand_on_base_x_N'), g('damping_on_sand_x_N')
        print(f'| {float(r["head_disp_mm"]):.1f} | {g("load_N"):.1f} | {pl:.1f} | {yw:.1f} | {tp:.1f} | {bs:.1f} | {dm:.1f} | {pl+yw+tp+bs-dm:.1f} |')
