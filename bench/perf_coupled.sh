#!/usr/bin/env bash
# Where the DEM rank's time goes in the coupled loading stage (what LIGGGHTS' timer calls "Other"): in.hload with
# shellfe plates on the closure set-up's specimen (2000 particles x36, 2 x 300 elements), 1 DEM rank, `perf record`
# attached to the lmp process for `seconds` once the loading has started, the samples grouped by the symbol they
# fall in: the particle-particle contacts (pair), the mesh walls' contacts and their history, the per-step geometry
# of the moving plate meshes, the rest of the time step, and waiting (MPI, the kernel). Prints the table and
# appends it to bench/results.md with the machine and date.
# usage: bench/perf_coupled.sh [seconds (12)] [build dir (build)]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
seconds=${1:-12}; build=$(cd "${2:-$top/build}" && pwd)
command -v perf > /dev/null || { echo "bench/perf_coupled.sh: perf is not installed (Debian: linux-perf)"; exit 1; }
source "$top/scripts/env.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$top/inputs" && mpirun -np 1 "$build/lmp" -in in.hload -var out "$work" -var N 2000 -var psd toyoura_psd_x36 \
   -var d_end 0.004 -var n_vtk 1 -var n_out 20 -var shellfe "$build/shellfe/shellfe" -log "$work/log.liggghts" \
   > "$work/stdout" 2>&1) &
job=$!
for _ in $(seq 600); do grep -q "coupled to a spawned partner" "$work/stdout" 2> /dev/null && break; sleep 1; done
sleep 2
pid=$(pgrep -x lmp -P "$(pgrep -P $job -x mpirun || echo 1)" || pgrep -nx lmp)
perf record -F 499 -p "$pid" -o "$work/perf.data" -- sleep "$seconds" > /dev/null 2>&1
wait $job
perf report -i "$work/perf.data" --no-children --sort symbol --stdio 2> /dev/null | grep -E "^ +[0-9.]+%" > "$work/symbols.txt"
table=$("$DSPILE_PYTHON" - "$work/symbols.txt" <<'PY'
import re, sys
groups = [  # (name, symbol patterns), first match wins
    ('pair: particle-particle contacts (rrlinear)', r'PairStyles::Granular|TangentialModel|RollingModel|SurfaceModel|NormalModel|CohesionModel|ContactModel'),
    ('mesh walls: contacts and their history', r'resolveTriSphere|resolveEdgeContact|resolveCornerContact|FixWallGran|Walls::Granular|FixContactHistoryMesh|MeshModuleStress|FixMeshSurface::add_particle|FixNeighlistMesh|ShellMeshContactTap'),
    ('moving meshes: per-step geometry', r'SurfaceMesh<|MultiNodeMesh<|TrackingMesh<|ShellMeshDeformer|recalc_surface_properties|FixShellCouple|ShellCouple'),
    ('neighbour lists', r'Neighbor::|NPair|NBin|granular_bin'),
    ('integration, damping, gravity, servo', r'FixNVESphere|FixDampingLocal|FixGravity|FixServo|FixWall|Verlet'),
    ('MPI, kernel, waiting', r'\[k\]|mca_|ompi_|opal_|MPI_|pthread|nanosleep|poll|sched_yield|__GI|clock_'),
]
tot = {g[0]: 0.0 for g in groups}
tot['other'] = 0.0
top = {g: [] for g in tot}
for line in open(sys.argv[1]):
    m = re.match(r'\s*([0-9.]+)%\s+(.*)$', line)
    if not m:
        continue
    pct, sym = float(m.group(1)), re.split(r'\s{2,}', m.group(2).strip())[0]
    name = next((g for g, pat in groups if re.search(pat, sym)), 'other')
    tot[name] += pct
    top[name].append((pct, re.sub(r'^\[\.\]\s*', '', sym)[:70]))
print('| part of the DEM time step | share of the samples [%] | largest symbols |')
print('|---|---|---|')
for g, v in tot.items():
    big = ', '.join(f'{s} {p:.1f}' for p, s in sorted(top[g], reverse=True)[:3])
    print(f'| {g} | {v:.1f} | {big} |')
PY
)
cpu=$(lscpu | grep -m1 'Model name' | cut -d: -f2 | xargs)
section="### DEM time in the coupled loading stage (bench/perf_coupled.sh), $(date -u '+%F %H:%M UTC') on $(uname -n), ${DSPILE_CORES:-$(nproc)} cores, $cpu
in.hload, 2000 particles x36, 2 x 300 elements, 1 DEM rank + 1 spawned shellfe; perf samples of the lmp process
(499 Hz, $seconds s of the loading stage), grouped by symbol; $(grep "^Loop time" "$work/stdout" | tail -1)

$table
"
echo "$section"
echo "$section" >> "$here/results.md"
