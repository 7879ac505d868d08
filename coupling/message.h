// Messages of the dspile coupling protocol (DEM side <-> structure side), independent of the transport.
//
// Protocol (version kProtocolVersion), all quantities SI (m, s, N):
//   DEM -> S  Hello      ints {version, units, interval_steps, motion (0 hold, 1 extrapolate), heads},
//                        value = DEM time step [s], reals = velocity per head, text = "SET DOF" per head
//                        (the coupling scheme, coupling_scheme.h)
//   S -> DEM  Mesh       the FE mesh (encode_mesh), or Abort(reason) if version/units differ or the structure's
//                        input contradicts the scheme
//   DEM -> S  MeshAck    ints {nodes, elements, checksum} of the mesh the DEM side received and accepted,
//                        or Abort(reason) if it refuses the mesh (counts/checksum not as expected)
//   S -> DEM  Ready      (or Abort(reason) if the acknowledged counts/checksum differ from the structure's)
//   per coupling interval:
//   DEM -> S  Forces     step, value = time span since the last exchange [s], ints {has_stiffness},
//                        reals = 3 per FE node [N], then (has_stiffness = 1) 3 per FE node interface stiffness [N/m]
//   S -> DEM  State      step (must equal the Forces step), reals = 3n contact-face positions [m],
//                        3n velocities [m/s], 3 per reaction set [N]
//   DEM -> S  Shutdown   step;  S -> DEM ShutdownAck
//   restart (version 2): at any time between exchanges (write_restart of the DEM side):
//   DEM -> S  SaveState     step                          S -> DEM  StateBlob  step, text = kind,
//                                                                   ints/reals = the partner's state (opaque)
//   once, right after the handshake (read_restart of the DEM side), before the first Forces:
//   DEM -> S  RestoreState  step, text/ints/reals = a StateBlob   S -> DEM  StateRestored  step
//   Non-finite numbers (NaN, inf) in Forces or State are refused with Abort naming the node and the step.
//   either    Abort      text = reason; the receiver stops with an error that quotes it.
//   version 4, before Hello, only to a structure started without its own input (MPMD, a new run whose structure
//   input the DEM side writes while it prepares the specimen; structure_input.h):
//   DEM -> S  Input      ints {version, length of the options}, text = options, then the input file's text
#ifndef DSPILE_COUPLING_MESSAGE_H
#define DSPILE_COUPLING_MESSAGE_H

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "shell_mesh.h"

namespace dspile {
namespace coupling {

// 2: SaveState / StateBlob / RestoreState; 3: the coupling scheme (motion law, heads) in Hello; 4: Input
constexpr std::int64_t kProtocolVersion = 4;
constexpr std::int64_t kUnitsSI = 1;  // the only unit system: m, kg, s, N

enum class MessageType : std::int64_t {
  Hello = 1,
  Mesh = 2,
  MeshAck = 3,
  Ready = 4,
  Forces = 5,
  State = 6,
  Shutdown = 7,
  ShutdownAck = 8,
  Abort = 9,
  SaveState = 10,
  StateBlob = 11,
  RestoreState = 12,
  StateRestored = 13,
  Input = 14,
};

const char *type_name(MessageType t);

struct Message {
  MessageType type = MessageType::Abort;
  std::int64_t step = 0;
  double value = 0;
  std::vector<std::int64_t> ints;
  std::vector<double> reals;
  std::string text;
};

// Any protocol failure: timeout, refused handshake, step mismatch, partner abort. what() is the full message.
// local() is true when only the rank that talks to the partner knows (a timeout there); otherwise every rank of
// the side throws the same error (messages are broadcast before they are checked).
class CouplingError : public std::runtime_error {
 public:
  explicit CouplingError(const std::string &what, bool local = false) : std::runtime_error(what), local_(local) {}
  bool local() const { return local_; }

 private:
  bool local_;
};

Message make_abort(const std::string &reason);

// Index of the first non-finite value of v (NaN or +-inf), or -1. Used on both sides to refuse such numbers.
long first_non_finite(const std::vector<double> &v);
// "force fy of FE node 1012 is nan": component i % 3 of node i / 3 of a 3-per-node array, named by its FE node id.
std::string describe_nodal(const ShellMesh &mesh, const std::string &what, std::size_t i, double value);

// Mesh <-> message. decode_mesh throws CouplingError naming what is malformed; it also checks that the
// checksum carried in the message equals the checksum of the decoded mesh (transport integrity).
Message encode_mesh(const ShellMesh &mesh);
ShellMesh decode_mesh(const Message &m);

}  // namespace coupling
}  // namespace dspile

#endif
