#include "shell_couple_rebuild.h"

#include <algorithm>

namespace LAMMPS_NS {

bool needs_rebuild(ShellCoupleState &s, const std::vector<double> &before, std::int64_t last_build, double skin,
                   double fraction) {
  if (last_build != s.last_build || s.positions_at_build.empty()) {
    s.last_build = last_build;
    s.positions_at_build = before;
  }
  double max2 = 0;
  for (std::size_t i = 0; i + 2 < s.positions.size(); i += 3) {
    double d2 = 0;
    for (int d = 0; d < 3; ++d) {
      const double e = s.positions[i + d] - s.positions_at_build[i + d];
      d2 += e * e;
    }
    max2 = std::max(max2, d2);
  }
  const double trigger = fraction * skin;
  return max2 > trigger * trigger;
}

}  // namespace LAMMPS_NS
