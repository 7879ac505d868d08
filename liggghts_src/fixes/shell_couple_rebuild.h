// When fix shell/couple asks LIGGGHTS for a neighbour-list rebuild. LIGGGHTS rebuilds once a mesh node moved half
// the skin, checked on the next step; the coupled meshes jump at exchanges, so the fix asks for the rebuild on the
// next step already once a node moved `fraction` of the skin since the last build (keyword rebuild_fraction).
#ifndef DSPILE_SHELL_COUPLE_REBUILD_H
#define DSPILE_SHELL_COUPLE_REBUILD_H

#include <cstdint>
#include <vector>

#include "shell_couple_state.h"

namespace LAMMPS_NS {

// s.positions: where the nodes are now; before: where they were before this move. last_build: Neighbor::lastcall
// (a new build makes `before` the new reference). True when a rebuild should be asked for.
bool needs_rebuild(ShellCoupleState &s, const std::vector<double> &before, std::int64_t last_build, double skin,
                   double fraction);

}  // namespace LAMMPS_NS

#endif
