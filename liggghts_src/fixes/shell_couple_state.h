// What fix shell/couple carries from one exchange to the next: the last exchange's nodal loads and the partner's
// answer, the forces summed over an interval (average yes), the neighbour-rebuild reference and the steps. This is
// what the restart record stores (shell_couple_restart.h). Arrays are 3 per FE node, in the partner's node order.
#ifndef DSPILE_SHELL_COUPLE_STATE_H
#define DSPILE_SHELL_COUPLE_STATE_H

#include <cstdint>
#include <vector>

namespace LAMMPS_NS {

struct ShellCoupleState {
  std::vector<double> forces;              // nodal forces of the last exchange [N]
  std::vector<double> stiffness;           // nodal interface stiffness of the last exchange [N/m] (empty: none)
  std::vector<double> positions;           // FE contact-face positions the meshes have now [m]
  std::vector<double> velocities;          // [m/s]
  std::vector<double> reactions;           // 3 per reaction set [N]
  std::vector<double> accum;               // sum of nodal forces (and stiffness) since the last exchange
  int accum_steps = 0;
  std::vector<double> positions_at_build;  // positions at the last neighbour-list build
  std::int64_t last_build = -1;            // step of that build (Neighbor::lastcall)
  std::int64_t last_step = -1;             // step of the last exchange
  std::int64_t start_step = 0;             // time origin for the first interval
  double sent_total[6] = {0, 0, 0, 0, 0, 0};  // force [N] and moment about the origin [N m] sent last
};

}  // namespace LAMMPS_NS

#endif
