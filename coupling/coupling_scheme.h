// The coupling scheme as the DEM input states it (fix shell/couple), sent to the structure in the Hello message so
// that it is stated once: the interval and time step, how the DEM face moves between exchanges, and the prescribed
// head motion. A partner whose own input states something else refuses it at the handshake, naming both values
// (StructurePartner::accept_scheme); one whose input states nothing takes the DEM side's.
#ifndef DSPILE_COUPLING_COUPLING_SCHEME_H
#define DSPILE_COUPLING_COUPLING_SCHEME_H

#include <cstdint>
#include <string>
#include <vector>

namespace dspile {
namespace coupling {

struct Message;

struct HeadMotion {
  std::string set;      // structure node set
  std::string dof;      // "ux" .. "rz"
  double velocity = 0;  // prescribed value = velocity * t, t = DEM time since the coupling started [m/s or rad/s]
};

struct CouplingScheme {
  std::int64_t interval_steps = 1;  // DEM steps per coupling interval
  double dt = 0;                    // DEM time step [s]
  bool stated = true;               // false: a Hello without the motion law and heads (they are then the partner's)
  bool extrapolated_motion = false; // fix shell/couple motion: hold (false) or extrapolate (true)
  std::vector<HeadMotion> heads;
};

const char *motion_name(bool extrapolated);  // "hold" / "extrapolate"
// "plate_left.u1 ux velocity 0.05" per head, joined by ", "; "none" without heads.
std::string describe_heads(const std::vector<HeadMotion> &heads);

// Hello layout: ints {version, units, interval, motion (0 hold, 1 extrapolate), heads}; value = dt;
// reals = velocity per head; text = "SET DOF" per head, one per line. A Hello of only the first three ints states
// no motion law and no heads. decode_scheme throws CouplingError on a malformed Hello.
void encode_scheme(const CouplingScheme &s, Message &hello);
CouplingScheme decode_scheme(const Message &hello);

}  // namespace coupling
}  // namespace dspile

#endif
