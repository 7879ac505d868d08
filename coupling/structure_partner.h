// The structure side of the coupling, as an abstract interface. shellfe implements it in partner mode (an
// adapter written by the lead around shellfe's API); the tests use a mock (tests/coupling/mock_partner.h).
//
// All methods are called collectively on every rank of the structure side, in this order per interval:
// set_forces, advance, positions, velocities, reaction (per set). Arrays are global (all FE nodes, in the order
// of mesh().node_ids); only rank 0's return values are sent, other ranks may return empty vectors.
#ifndef DSPILE_COUPLING_STRUCTURE_PARTNER_H
#define DSPILE_COUPLING_STRUCTURE_PARTNER_H

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "coupling_scheme.h"
#include "shell_mesh.h"

namespace dspile {
namespace coupling {

// The state a partner needs to continue a run exactly (restart), opaque to the protocol. `kind` names the partner
// type and format (e.g. "shellfe 1"), so that a state is never restored into another kind of partner.
struct PartnerStateBlob {
  std::string kind;
  std::vector<std::int64_t> ints;
  std::vector<double> reals;
};

class StructurePartner {
 public:
  virtual ~StructurePartner() = default;

  // The coupling scheme the DEM input states (Hello), before mesh(). A partner whose own input states another
  // motion law or other heads throws (std::exception) with a message naming both; one whose input states none takes
  // the DEM side's. Default: accepted (the partner has no scheme of its own).
  virtual void accept_scheme(const CouplingScheme &) {}

  // The reference FE mesh (mid-surface), plates (thickness, sand side) and reaction set names. Called once.
  virtual ShellMesh mesh() = 0;

  // Contact forces from the sand on the contact-face nodes at DEM step `step`, 3 per FE node [N], and (when the
  // DEM side estimates it, else empty) the interface stiffness: 3 per FE node [N/m], the diagonal of the sand
  // contacts' stiffness at the sent positions, so that the force on node i changes by about -K_i (u_i - u_sent,i)
  // when the face moves. A quasi-static structure adds K to its tangent and K u_sent to its load: the staggered
  // exchange is then stable even when the contacts are much stiffer than the plate (doc/reference.md section 7).
  virtual void set_forces(std::int64_t step, const std::vector<double> &forces,
                          const std::vector<double> &interface_stiffness) = 0;

  // Advances the structure by dt [s] (the DEM time since the last exchange) to its state at `step`, under the
  // forces of set_forces plus whatever the structure applies itself (pressure, prescribed head motion ...).
  virtual void advance(std::int64_t step, double dt) = 0;

  // Contact-face node positions [m] and velocities [m/s], 3 per FE node: the mid-surface moved by the solution,
  // plus thickness/2 along the current director toward the sand.
  virtual std::vector<double> positions() = 0;
  virtual std::vector<double> velocities() = 0;

  // Reaction force [N] on a node set named in mesh().reaction_sets.
  virtual std::array<double, 3> reaction(const std::string &set) = 0;

  // Clean end of the coupled run (write results, free solvers).
  virtual void finish() {}

  // Restart support (fix shell/couple with write_restart / read_restart): everything the next advance depends on,
  // so that save -> restore in a fresh partner gives the same next answers, bit for bit. restore_state is called
  // right after the handshake, before any set_forces; it throws (std::exception) when the blob is not its own.
  // The defaults refuse: a partner without restart support ends a write_restart with a clear message.
  virtual PartnerStateBlob save_state() { throw std::runtime_error("this structure partner cannot save its state (no restart support)"); }
  virtual void restore_state(const PartnerStateBlob &) {
    throw std::runtime_error("this structure partner cannot restore a saved state (no restart support)");
  }
};

}  // namespace coupling
}  // namespace dspile

#endif
