// Partner mode's part of a shellfe input (shellfe -partner, coupled to LIGGGHTS' fix shell/couple): which element
// sets are plates in contact with sand and on which side, which node sets are moved at a constant velocity, which
// reactions are sent, and the DEM side's motion law. The FE core only keeps the input's `partner` lines
// (Problem::partner_commands); this is where they mean something (doc/shellfe.md, partner mode).
#ifndef SHELLFE_PARTNER_PARTNER_SPEC_H
#define SHELLFE_PARTNER_PARTNER_SPEC_H

#include <optional>
#include <string>
#include <vector>

#include "shellfe/problem.h"

namespace shellfe {

struct PartnerSpec {
  struct Plate {
    std::string element_set;
    int sand_side = +1;  // +1: the sand is on the side of the element normal u x v, -1: opposite
  };
  struct Head {
    std::string set;
    int dof = 0;
    double velocity = 0;  // prescribed value = velocity * t, t = DEM time since the coupling started [s]
  };
  std::vector<Plate> plates;
  std::vector<Head> heads;
  std::vector<std::string> reactions;  // node sets whose reaction forces are sent with every state
  // The DEM side's motion between exchanges (fix shell/couple `motion`): false = hold (the face stays where it
  // was sent), true = extrapolate (it moves on with the sent velocities). The interface springs are anchored
  // where the DEM face was at the exchange step: the sent state, or the sent state moved on by v dt. Unset: the
  // input does not state it and the partner takes the DEM side's (sent at the handshake).
  std::optional<bool> extrapolated_motion;
};

// The input's `partner plate | head | reaction | motion` lines, checked against the problem's sets; an error names
// the file and line as the input reader does (shellfe::Error).
PartnerSpec read_partner_spec(const Problem &p);

// A partner head moves its dof: a prescribed one (added, value 0 until the partner moves it, unless `fix` gave it),
// or, if a `spring` holds that dof, the spring's support (an actuator behind a compliant loading frame).
void prescribe_heads(Problem &p, const std::vector<PartnerSpec::Head> &heads);

}  // namespace shellfe

#endif
