// keep_pair_lists_across_runs (neighbor_lists_kept.h): LIGGGHTS 3.8's Neighbor::init without its stale page sizes.
#include "neighbor_lists_kept.h"

#include <map>
#include <utility>

#include "lammps.h"
#include "neighbor.h"

namespace dspile {

void keep_pair_lists_across_runs(LAMMPS_NS::LAMMPS *lmp) {
  // (one, page) as the previous init of each LAMMPS instance saw them (one entry per instance: the tests run
  // several in one process)
  static std::map<const LAMMPS_NS::LAMMPS *, std::pair<int, int>> seen;
  LAMMPS_NS::Neighbor *nb = lmp->neighbor;
  const std::pair<int, int> now{nb->oneatom, nb->pgsize};
  const auto it = seen.find(lmp);
  if (it != seen.end() && it->second == now) {
    nb->old_oneatom = now.first;
    nb->old_pgsize = now.second;
  }
  seen[lmp] = now;
}

}  // namespace dspile
