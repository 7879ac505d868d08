// The DEM side of the protocol (used by fix shell/couple): handshake, one force/state exchange per coupling
// interval with the step number checked, shutdown, abort. Every DEM rank calls every method (collectively);
// failures throw CouplingError with a message meant for the user.
#ifndef DSPILE_COUPLING_DEM_CLIENT_H
#define DSPILE_COUPLING_DEM_CLIENT_H

#include <memory>

#include "coupling_scheme.h"
#include "structure_input.h"
#include "structure_partner.h"
#include "transport.h"

namespace dspile {
namespace coupling {

// The coupling scheme (coupling_scheme.h) and what the DEM input expects of the mesh, sent or checked at the
// handshake.
struct HandshakeRequest {
  std::int64_t interval_steps = 1;  // DEM steps per coupling interval
  double dt = 0;                    // DEM time step [s]
  bool extrapolated_motion = false; // fix shell/couple motion extrapolate (false: hold)
  std::vector<HeadMotion> heads;    // prescribed head motion (empty: the DEM input states none)
  // Optional expectations of the DEM input (-1: none). A mesh with other counts is refused at the handshake.
  std::int64_t expect_nodes = -1;
  std::int64_t expect_elements = -1;
};

struct PartnerState {
  std::vector<double> positions;   // 3 per FE node [m], contact face
  std::vector<double> velocities;  // 3 per FE node [m/s]
  std::vector<double> reactions;   // 3 per reaction set [N]
};

class DemClient {
 public:
  explicit DemClient(std::unique_ptr<Transport> transport) : t_(std::move(transport)) {}

  // Sends the structure its input (structure_input.h): before the handshake, to a structure started without one.
  void send_input(const StructureInput &input);
  // Hello -> Mesh -> MeshAck -> Ready. Refusing the mesh sends Abort(reason) to the partner, then throws.
  const ShellMesh &handshake(const HandshakeRequest &req);

  // Forces (3 per FE node [N]) at `step`, dt = time since the last exchange [s], optional interface stiffness
  // (3 per FE node [N/m], see StructurePartner::set_forces; empty: none); returns the partner's state at the same
  // step (checked). Non-finite forces (refused before sending) and a non-finite answer throw CouplingError naming the
  // value, the FE node and the step; the partner is told with Abort.
  PartnerState exchange(std::int64_t step, double dt, const std::vector<double> &forces,
                        const std::vector<double> &interface_stiffness = {});

  // Restart: the partner's state at `step` (SaveState -> StateBlob; every DEM rank gets it), and, right after the
  // handshake of a restarted run, the partner restored from it (RestoreState -> StateRestored).
  PartnerStateBlob save_state(std::int64_t step);
  void restore_state(std::int64_t step, const PartnerStateBlob &blob);

  void shutdown(std::int64_t step);
  // Best effort: tells the partner why the DEM side stops. Never throws.
  void abort(const std::string &reason) noexcept;

  const ShellMesh &mesh() const { return mesh_; }
  bool connected() const { return ready_ && !closed_; }

 private:
  Message expect(MessageType type, const std::string &awaited, std::int64_t step);

  std::unique_ptr<Transport> t_;
  ShellMesh mesh_;
  bool ready_ = false, closed_ = false;
};

}  // namespace coupling
}  // namespace dspile

#endif
