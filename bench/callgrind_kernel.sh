#!/usr/bin/env bash
# Instruction counts of the contact kernel (issue 13): rrlinear + damping/local against LIGGGHTS' hooke/stiffness
# + epsd2 + viscous, both under valgrind --tool=callgrind on the same small packing, 1 rank, counting only the
# time loop (Verlet::run, so reading the data file and the setup are left out). Prints Ir per contact per step, in
# total and per function (callgrind_annotate, inclusive of what the compiler inlined into each function).
# Instruction counts do not weigh divisions, square roots or cache misses by their cost; the loop-time ratio of
# bench/contact_kernel.sh is the measure, this says where the instructions go.
# usage: bench/callgrind_kernel.sh [N particles (2000)] [steps (200)] [keep dir]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
source "$top/scripts/env.sh"
N=${1:-2000}; steps=${2:-200}
work=${3:-$(mktemp -d)}; mkdir -p "$work"
lmp="$top/build/lmp"
cd "$here"
if [[ ! -f "$work/kernel_packing.data" ]]; then
  mpirun -np 2 "$lmp" -in "$top/inputs/in.density" -var inputs "$top/inputs" -var out "$work" -var N "$N" \
    -var fric_prep 0.1 -var packing_out "$work/kernel_packing.data" -log "$work/log.prepare" > /dev/null
fi
# contacts of the packing: the first thermo line's contact count (in.kernel_run prints it as c_ncontacts)
for law in builtin rrlinear; do
  valgrind --tool=callgrind --collect-atstart=no --toggle-collect='LAMMPS_NS::Verlet::run(int)' \
    --callgrind-out-file="$work/callgrind.$law" \
    "$lmp" -in in.kernel_run -var law $law -var steps "$steps" -var thermo_every "$steps" -var out "$work" \
    -log "$work/log.cg.$law" > /dev/null 2> "$work/valgrind.$law"
done
python3 - "$work" "$steps" <<'PY'
import re, subprocess, sys
work, steps = sys.argv[1], int(sys.argv[2])
def contacts(law):
    # thermo lines: step atoms ke cpu contacts; mean of the first and last line of the run
    rows = []
    for line in open(f"{work}/log.cg.{law}"):
        w = line.split()
        if len(w) == 5 and w[0].isdigit():
            rows.append(float(w[4]))
    return sum(rows) / len(rows)
def functions(law):
    out = subprocess.run(["callgrind_annotate", "--inclusive=no", "--threshold=99.5", f"{work}/callgrind.{law}"],
                         capture_output=True, text=True, check=True).stdout
    total = int(re.search(r"^([\d,]+) \(100\.0%\)\s+PROGRAM TOTALS", out, re.M).group(1).replace(",", ""))
    rows = []
    for m in re.finditer(r"^\s*([\d,]+) \(\s*([\d.]+)%\)\s+(\S.*)$", out, re.M):
        if "PROGRAM TOTALS" in m.group(3): continue
        rows.append((int(m.group(1).replace(",", "")), m.group(3)))
    return total, rows
for law in ("builtin", "rrlinear"):
    nc = contacts(law)
    total, rows = functions(law)
    per = nc * steps
    print(f"## {law}: {nc:.0f} contacts, {steps} steps: {total/per:.1f} Ir per contact-step in total")
    for ir, name in rows[:12]:
        if ir / per < 0.5: break
        short = re.sub(r"\(.*", "", name.split(":", 1)[-1] if name.startswith("/") or name.startswith("???") else name)
        print(f"  {ir/per:8.1f}  {name[:150]}")
PY
