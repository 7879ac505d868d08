#!/usr/bin/env bash
# Contact-kernel benchmark (goal: rrlinear at least as fast as the fastest peer): particle-steps per second of
# dspile's rrlinear + damping/local against LIGGGHTS' hooke/stiffness + epsd2 + fix viscous and against Debian's
# LAMMPS (/usr/bin/lmp, pair_style granular hooke + linear_history + rolling sds + fix viscous, bench/in.kernel_lammps)
# on the same dense periodic packing (the triaxial specimen at 50 kPa), same steps, ranks, dt and skin, in the same
# run. Prints a table and appends it to bench/results.md with the machine and date.
# usage: bench/contact_kernel.sh [N particles (8000)] [steps (20000)] [ranks (2)]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
source "$top/scripts/env.sh"
source "$top/bench/lib/machine.sh"   # bench_machine
N=${1:-8000}; steps=${2:-20000}; np=${3:-2}
lmp="$top/build/lmp"
work=$(mktemp -d)
cd "$here"
# the packing: the triaxial test's specimen, confined at 50 kPa (inputs/in.density: Z about 5, porosity 0.387)
mpirun -np "$np" "$lmp" -in "$top/inputs/in.density" -var inputs "$top/inputs" -var out "$work" -var N "$N" \
  -var fric_prep 0.1 -var packing_out "$work/kernel_packing.data" -log "$work/log.prepare" > /dev/null
grep "^density test" "$work/log.prepare"
python3 "$here/liggghts_to_lammps_data.py" "$work/kernel_packing.data" "$work/kernel_packing.lammps.data"
peer=/usr/bin/lmp   # Debian's lammps package (scripts/install-deps.sh)
export OMP_NUM_THREADS=1   # Debian's LAMMPS is built with OpenMP; one thread per rank as the others (nproc
                           # obeys it, hence nproc --all for the machine line)
loop_time() { grep -m1 "^Loop time" "$1" | awk '{print $4}'; }
# force-computation time: LIGGGHTS prints "Pair  time (%) = T (P)", LAMMPS a table row "Pair | min | avg | ..."
pair_time() { awk '/^Pair  *time/{print $5; exit} /^Pair  *\|/{print $5; exit}' "$1"; }
contacts() { grep -m1 "^Total # of neighbors" "$1" | awk '{print $6}'; }
declare -A t pt
for law in builtin rrlinear lammps builtin rrlinear lammps; do   # alternate, twice: a busy moment hits all alike
  if [[ $law == lammps ]]; then
    mpirun -np "$np" "$peer" -in in.kernel_lammps -var steps "$steps" -var out "$work" -log "$work/log.$law" > /dev/null
  else
    mpirun -np "$np" "$lmp" -in in.kernel_run -var law $law -var steps "$steps" -var out "$work" \
      -log "$work/log.$law" > /dev/null
  fi
  t[$law]="${t[$law]:-} $(loop_time "$work/log.$law")"
  pt[$law]="${pt[$law]:-} $(pair_time "$work/log.$law")"
  cp "$work/log.$law" "$work/last.$law"
done
best() { tr ' ' '\n' <<<"$1" | grep . | sort -g | head -1; }
tb=$(best "${t[builtin]}"); tr=$(best "${t[rrlinear]}"); tl=$(best "${t[lammps]}")
pps() { python3 -c "print(f'{$N*$steps/$1:.4g}')"; }
pps_b=$(pps "$tb"); pps_r=$(pps "$tr"); pps_l=$(pps "$tl")
ratio=$(python3 -c "print(f'{$tb/$tr:.3f}')"); ratio_l=$(python3 -c "print(f'{$tl/$tr:.3f}')")
ratio_f=$(python3 -c "print(f'{min($tb,$tl)/$tr:.3f}')")
fastest=$(python3 -c "print('LIGGGHTS builtin' if $tb <= $tl else 'LAMMPS granular')")
# On a shared machine the loop time of 2 ranks is mostly waiting in Comm for a descheduled partner; the pair
# (force) time is the kernel's own, so its ratio is given too.
pb=$(best "${pt[builtin]}"); pr=$(best "${pt[rrlinear]}"); pl=$(best "${pt[lammps]}")
pratio_f=$(python3 -c "print(f'{min($pb,$pl)/$pr:.3f}')")

breakdown=$(sed -n '/^Pair  *time/,/^Other/p' "$work/last.rrlinear" | sed 's/^/    /')
machine="$(bench_machine)"
table="### contact kernel, $(date -u +%F) on $machine
N = $N particles, $steps steps, $np MPI ranks, dt 2e-6 s, skin 0.13 mm, newton off (best of 2 each, alternated)

| law | loop time [s] | particle-steps/s | pair time [s] |
|---|---|---|---|
| LIGGGHTS hooke/stiffness + epsd2 + viscous | $tb | $pps_b | $pb |
| LAMMPS ($(dpkg-query -W -f='${Version}' lammps 2>/dev/null)) granular hooke + linear_history + sds + viscous | $tl | $pps_l | $pl |
| dspile rrlinear + damping/local | $tr | $pps_r | $pr |
| ratio rrlinear / LIGGGHTS builtin | | $ratio | |
| ratio rrlinear / LAMMPS granular | | $ratio_l | |
| ratio rrlinear / fastest peer ($fastest) (goal >= 1.0) | | $ratio_f | $pratio_f |

what differs between the laws (same packing, friction 0.65, rolling friction 0.2, no contact damping):

| | rrlinear (dspile) | hooke/stiffness + epsd2 (LIGGGHTS) | granular hooke + sds (LAMMPS) |
|---|---|---|---|
| kn | per pair from the radii: pi Emod min(R1,R2)^2/(R1+R2), Emod 2.5e7 Pa | one kn = 4.7e4 N/m | one kn = 4.7e4 N/m |
| ks | kn/kratio, kratio 2 | one kt = 2.35e4 N/m | one kt = 2.35e4 N/m |
| shear spring turned with the contact | projected | projected | projected and rescaled |
| rolling stiffness, limit | ks Reff^2, 0.2 Reff Fn | kt Reff^2, 0.2 Reff Fn | k_roll Reff^2 (k_roll = kt), 0.2 Reff Fn |
| rolling moment turned with the contact | projected and rescaled | kept in global axes | displacement projected and rescaled |
| damping | local (PFC) 0.5, per atom | fix viscous 1e-3 | fix viscous 1e-3 |

timer breakdown of the rrlinear run:
$breakdown
"
echo "$table"
echo "$table" >> "$here/results.md"
rm -rf "$work"
