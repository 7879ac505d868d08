"""shellfe in partner mode (`shellfe -in plates.in -partner`) coupled to lmp through fix shell/couple, checked
against shellfe's standalone run of the same input (the independent reference: the same plate, the same head
displacements, no coupling).

The plate (60 mm-class aluminium strip, 16 x 40 mm, 0.5 mm, base clamped, head moved in X at 0.05 m/s with its
rotation about Y held) has no sand, so the forces sent are zero and the coupled structure must follow exactly the
load steps of the standalone static ramp: exchange k (every 10 DEM steps of 2e-5 s) sets the head to v t_k, the
standalone step k of 50 sets it to D k/50 with D = v t_50 = 0.5 mm.

Cases:
  spawn_np1   lmp on 1 rank spawns the partner
  spawn_np2   lmp on 2 ranks spawns the partner
  mpmd        mpirun -np 1 lmp ... : -np 1 shellfe -in plates.in -partner
  bad_partner_input   a partner input error (sand_side 2) stops the DEM run at the handshake with the message
  scheme_motion       the partner input states `partner motion extrapolate`, the fix motion hold (default): refused
                      at the handshake, the message names both
  scheme_head         the fix states `head A.v1 ux velocity 0.04`, the partner input 0.05: refused, both named
  no_dem_side         `shellfe -in plates.in -partner` started alone: clear error
  newton_fails        the partner's Newton does not converge (max_iter 1, no cutbacks) at the first exchange: the
                      partner answers with Abort, both sides end with the Newton message and the step
Checks: the head and base reactions the DEM side receives (f_cpl, printed with 17 digits) equal the standalone
reaction CSV (10 digits) to 1e-9 of the head force (the components that vanish in exact arithmetic carry the
Newton tolerance's round-off, ~1e-10 of it); the partner's own output (reaction CSV, plate VTU displacements)
equals the standalone output (CSV to 1e-9 of the head force, displacements to 1e-12 of the head displacement); the three runs print
identical thermo output; head and base reactions balance (no other load on the plate).

usage: python3 -m pytest run_shellfe_partner_cases.py   (lmp, shellfe and mpiexec from DSPILE_LMP / DSPILE_SHELLFE /
DSPILE_MPIEXEC)
A run that does not end within 120 s is a failure (a hang), not a timing assertion.
"""
import csv
import os

import pytest

from dspile_checks import (LMP, MPIEXEC, SHELLFE, SMALL_CONTACT_MODEL, need, run as run_guarded, thermo_lines,
                          vtk_array)

GUARD = 120.0  # [s]

V_HEAD = 0.05      # [m/s]
DT = 2e-5          # [s] DEM time step
EVERY = 10         # DEM steps per exchange
EXCHANGES = 50
D_HEAD = V_HEAD * DT * EVERY * EXCHANGES  # 5e-4 m

PLATES = f"""# one plate in the y-z plane, normal +x; sand (none here) on the -x side
material E 7e10 nu 0.3 thickness 5e-4 density 2700
plate A origin 0.002 0.002 0 axis_u 0 1 0 axis_v 0 0 1 size 0.016 0.04 divisions 4 8
fix A.v0 clamp
fix A.v1 ux {D_HEAD!r} ry 0          # standalone: the head displacement at the end of the ramp
analysis static nonlinear steps {EXCHANGES}
output plate every 10
partner plate A sand_side -1
partner head A.v1 ux velocity {V_HEAD!r}   # partner mode: the head at v t
partner reaction A.v1
partner reaction A.v0
"""

INPUT = """units si
atom_style granular
atom_modify map array sort 0 0.0
boundary f f f
newton off
communicate single vel yes
region box block -0.01 0.01 0 0.02 -0.005 0.05 units box
create_box 2 box
""" + SMALL_CONTACT_MODEL + """timestep {dt}
fix cpl all shell/couple {partner} every {every} timeout 60 interface_stiffness secant 1
fix A all mesh/surface/stress file A.stl type 2
fix wall all wall/gran model hooke/stiffness tangential history mesh n_meshes 1 meshes A
fix nve all nve/sphere
thermo_style custom step f_cpl[1] f_cpl[7] f_cpl[8] f_cpl[9] f_cpl[10] f_cpl[11] f_cpl[12]
thermo_modify format float %.17g
thermo {thermo}
run {steps}
"""


def run(cmd, cwd):
    return run_guarded(cmd, cwd, GUARD)


def thermo_values(text):
    return [[float(x) for x in line.split()] for line in thermo_lines(text)]


def reactions_csv(path):
    """shellfe's plate_reactions.csv: the header's names, and the rows as lists of floats"""
    with open(path, newline='') as f:
        rows = [r for r in csv.reader(f) if r]
    return rows[0], [[float(x) for x in r] for r in rows[1:]]


def vtu_displacements(path):
    return vtk_array(path, 'displacement')


SPAWN = f'partner spawn {SHELLFE} args "-in plates.in -partner"'
COUPLED = {'spawn_np1': (1, False), 'spawn_np2': (2, False), 'mpmd': (1, True)}   # name: DEM ranks, MPMD launch
FIRST = 'spawn_np1'   # the others' thermo output is compared with this run's


def setup_case(d, name, plates, partner, thermo, steps):
    """folder d/name with the partner input plates.in and the DEM input in.plate"""
    w = os.path.join(d, name)
    os.makedirs(w)
    open(os.path.join(w, 'plates.in'), 'w').write(plates)
    open(os.path.join(w, 'in.plate'), 'w').write(INPUT.format(partner=partner, dt=DT, every=EVERY, thermo=thermo,
                                                              steps=steps))
    return w


def dem_alone(w):
    """lmp on 1 rank on w/in.plate (the partner spawned): exit code, output"""
    rc, out, _ = run(MPIEXEC + ['-np', '1', LMP, '-in', 'in.plate'], w)
    return rc, out


@pytest.fixture(scope='module')
def work(tmp_path_factory):
    need(LMP, 'DSPILE_LMP')
    need(SHELLFE, 'DSPILE_SHELLFE')
    return str(tmp_path_factory.mktemp('shellfe_partner'))


@pytest.fixture(scope='module')
def standalone(work):
    """shellfe's standalone run of the plate: folder, reaction CSV columns and rows, last VTU name and its
    displacements, the head reaction Fx at the end"""
    ref = os.path.join(work, 'standalone')
    os.makedirs(ref)
    open(os.path.join(ref, 'plates.in'), 'w').write(PLATES)
    rc, out, t = run(MPIEXEC + ['-np', '1', SHELLFE, 'plates.in'], ref)
    assert rc == 0, 'standalone shellfe run failed:\n' + out[-2000:]
    names, ref_rows = reactions_csv(os.path.join(ref, 'plate_reactions.csv'))
    col = {n: i for i, n in enumerate(names)}
    last_vtu = sorted(f for f in os.listdir(ref) if f.endswith('.vtu'))[-1]
    u_ref = vtu_displacements(os.path.join(ref, last_vtu))
    head_fx = ref_rows[-1][col['A.v1:Fx']]
    print(f'standalone: head displacement {D_HEAD:g} m, head reaction Fx {head_fx:.10g} N, '
          f'max |u| {max(abs(x) for x in u_ref):.6g} m')
    return dict(dir=ref, col=col, rows=ref_rows, last_vtu=last_vtu, u=u_ref, head_fx=head_fx)


@pytest.fixture(scope='module')
def coupled(work):
    """the coupled run `name` of COUPLED (run once, on first use): folder, exit code, output"""
    done = {}

    def get(name):
        if name not in done:
            np, mpmd = COUPLED[name]
            w = setup_case(work, name, PLATES, 'partner mpmd' if mpmd else SPAWN, EVERY * 10, EVERY * EXCHANGES)
            cmd = MPIEXEC + ['-np', str(np), LMP, '-in', 'in.plate']
            if mpmd:
                cmd += [':', '-np', '1', SHELLFE, '-in', 'plates.in', '-partner']
            rc, out, t = run(cmd, w)
            print(f'{name}: {t:.1f} s')
            done[name] = (w, rc, out)
        return done[name]
    return get


@pytest.fixture(params=list(COUPLED))
def case(request, coupled, standalone):
    """a coupled run that ended cleanly: name, folder, thermo rows"""
    name = request.param
    w, rc, out = coupled(name)
    assert rc == 0, f'{name}: run did not end cleanly (exit {rc}):\n' + out[-2000:]
    return name, w, thermo_values(out)


def test_standalone_head_moved_as_prescribed(standalone):
    u = standalone['u']
    ux_max = max(abs(u[3 * k]) for k in range(len(u) // 3))
    assert abs(ux_max - D_HEAD) < 1e-15, f'standalone head moved {ux_max} m, prescribed {D_HEAD} m'


def test_thermo_line_per_output_row(case, standalone):
    # thermo every 10 exchanges = every output row of the standalone CSV (rows 0, 10, ..., 50 exchanges)
    name, _, th = case
    assert len(th) == len(standalone['rows']), f'{name}: {len(th)} thermo lines, wanted {len(standalone["rows"])}'


def test_reactions_received_equal_standalone(case, standalone):
    name, _, th = case
    col, head_fx = standalone['col'], standalone['head_fx']
    worst = 0.0
    for t_row, r_row in zip(th, standalone['rows']):
        for k, key in enumerate(['A.v1:Fx', 'A.v1:Fy', 'A.v1:Fz', 'A.v0:Fx', 'A.v0:Fy', 'A.v0:Fz']):
            worst = max(worst, abs(t_row[2 + k] - r_row[col[key]]) / abs(head_fx))
    print(f'{name}: last head Fx received {th[-1][2]!r} N; max difference {worst:.2e} of the head force')
    assert worst < 1e-9, f'{name}: reactions received differ from standalone by {worst:.3e} of the head force'


def test_zero_force_sent(case):
    name, _, th = case
    assert all(r[1] == 0 for r in th), f'{name}: force sent without sand: {[r[1] for r in th]}'


def test_head_and_base_reactions_balance(case, standalone):
    name, _, th = case
    balance = max(abs(r[2] + r[5]) for r in th)
    assert balance < 1e-8 * abs(standalone['head_fx']), f'{name}: head and base reactions differ by {balance:.3e} N'


def test_partner_reaction_csv_equals_standalone(case, standalone):
    # The partner's own reaction CSV (same writer, 10 digits): components that vanish in exact arithmetic
    # differ at the Newton tolerance's round-off (~1e-10 of the head force), the others agree to all digits.
    name, w, _ = case
    ref_rows = standalone['rows']
    _, rows = reactions_csv(os.path.join(w, 'plate_reactions.csv'))
    worst_csv = max(abs(a - b) for r, q in zip(rows, ref_rows) for a, b in zip(r[2:], q[2:])) / abs(standalone['head_fx'])
    assert len(rows) == len(ref_rows) and worst_csv < 1e-9, \
        f'{name}: partner reaction CSV {len(rows)} rows (standalone {len(ref_rows)}), difference {worst_csv:.3e}'


def test_node_displacements_equal_standalone(case, standalone):
    name, w, _ = case
    u_ref = standalone['u']
    u = vtu_displacements(os.path.join(w, standalone['last_vtu']))
    du = max(abs(a - b) for a, b in zip(u, u_ref)) if len(u) == len(u_ref) else float('inf')
    print(f'{name}: max node displacement difference {du:.2e} m')
    assert du < 1e-12 * D_HEAD, f'{name}: node displacements differ from standalone by {du:.3e} m'


@pytest.mark.parametrize('name', [n for n in COUPLED if n != FIRST])
def test_thermo_identical_to_first_run(name, coupled):
    runs = {n: coupled(n) for n in (FIRST, name)}
    for n, (_, rc, out) in runs.items():
        assert rc == 0, f'{n}: run did not end cleanly (exit {rc}):\n' + out[-2000:]
    th, th0 = thermo_values(runs[name][2]), thermo_values(runs[FIRST][2])
    assert th == th0, f'{name}: thermo differs from {FIRST}:\n{th[-1]}\n{th0[-1]}'


def test_bad_partner_input(work):
    # the partner refuses the handshake, the DEM run stops with the partner's message
    w = setup_case(work, 'bad_partner_input',
                   PLATES.replace('partner plate A sand_side -1', 'partner plate A sand_side 2'), SPAWN, 100, 100)
    rc, out = dem_alone(w)
    assert rc not in (0, None) and 'ERROR' in out and "sand_side '2' not allowed" in out, \
        f'bad partner input: the DEM run did not stop with the partner\'s message (exit {rc}):\n' + out[-1500:]


# The coupling scheme is the DEM input's (sent at the handshake): a partner input that states another motion law
# or another head velocity is refused, and the message names both values.
@pytest.mark.parametrize('name, plates, partner, want', [
    ('scheme_motion', PLATES + 'partner motion extrapolate\n', SPAWN,
     ['states motion hold', 'partner motion extrapolate']),
    ('scheme_head', PLATES, SPAWN + ' head A.v1 ux velocity 0.04',
     ['states head A.v1 ux velocity 0.04', f'partner head A.v1 ux velocity {V_HEAD!r}'])], ids=['scheme_motion', 'scheme_head'])
def test_scheme_mismatch_refused_at_handshake(work, name, plates, partner, want):
    w = setup_case(work, name, plates, partner, 100, 100)
    rc, out = dem_alone(w)
    errs = [l for l in out.splitlines() if 'ERROR' in l and 'coupling scheme mismatch' in l]
    print(f'{name}: ' + (errs[0].strip() if errs else '(no message)'))
    assert rc not in (0, None) and any(all(x in l for x in want) for l in errs), \
        f'{name}: DEM run not refused at the handshake with both values {want} (exit {rc}):\n' + out[-1500:]


def test_newton_fails(work):
    # Newton failure in partner mode: an Abort with the solver's message, the DEM run stops at that step (no hang).
    w = setup_case(work, 'newton_fails', PLATES.replace(f'analysis static nonlinear steps {EXCHANGES}',
                                                        'analysis static nonlinear steps 1 max_iter 1 cutbacks 0'),
                   SPAWN, 100, 100)
    rc, out = dem_alone(w)
    errs = [l for l in out.splitlines() if 'ERROR' in l]
    print('newton_fails: ' + ' || '.join(e.strip() for e in errs[:2]))
    assert rc not in (0, None) and any('aborted' in l and f'at step {EVERY}' in l and 'Newton did not converge' in l
                                       for l in errs), \
        f'newton_fails: the DEM run did not stop with the partner\'s Newton message and the step (exit {rc}):\n' + \
        out[-1500:]


def test_partner_without_dem_side(standalone):
    rc, out, _ = run(MPIEXEC + ['-np', '1', SHELLFE, '-in', 'plates.in', '-partner'], standalone['dir'])
    assert rc not in (0, None) and 'not started by a DEM' in out, \
        f'-partner run without a DEM side: no clear error (exit {rc}):\n' + out[-800:]
