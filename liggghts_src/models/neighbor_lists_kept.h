// Keeps LIGGGHTS 3.8's pair neighbour lists, and with them the contact histories, across `run` boundaries.
//
// The defect: `neigh_modify one N` / `page N` store the replaced values in Neighbor::old_oneatom / old_pgsize, and
// Neighbor::init (every run's init) rebuilds all lists from scratch when the current values differ from the old
// ones, but never updates the old ones afterwards (LAMMPS later does). After a single neigh_modify that changes
// `one` or `page`, every run's init therefore makes new, empty lists. The pair contact histories (shear spring,
// rolling moment) live in those lists between two reneighbourings, so every run after the first started with all
// of them at zero. Measured on in.hload's wall compression (800 grains, a run split at step 44000): the set-up
// found 0 of 450 contact partners; one step later the torques were 0.40 of the uninterrupted run's.
//
// keep_pair_lists_across_runs() does what LAMMPS' Neighbor::init does at its end, one init late: if `one` and
// `page` are the values the previous init saw (so the lists already have them), the old values are set to them
// and Neighbor::init keeps the lists. The first init after a real change still rebuilds them, as it must.
// Call it once per init before Neighbor::init: the rrlinear normal model does, from the pair's
// connectToProperties (PairGran::init_style).
#ifndef DSPILE_NEIGHBOR_LISTS_KEPT_H
#define DSPILE_NEIGHBOR_LISTS_KEPT_H

namespace LAMMPS_NS {
class LAMMPS;
}

namespace dspile {

void keep_pair_lists_across_runs(LAMMPS_NS::LAMMPS *lmp);

}  // namespace dspile

#endif
